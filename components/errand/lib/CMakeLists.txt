# lineup::errand: the coffee errand (paper, Table 2) as a state machine, and the map's named
# places. No middleware; yaml-cpp only for the places file.
add_library(lineup_errand STATIC src/errand.cpp src/places.cpp)
add_library(lineup::errand ALIAS lineup_errand)
target_include_directories(lineup_errand PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(lineup_errand PUBLIC cxx_std_20)
target_link_libraries(lineup_errand PRIVATE yaml-cpp)
set_target_properties(lineup_errand PROPERTIES POSITION_INDEPENDENT_CODE ON)
lineup_set_warnings(lineup_errand)
