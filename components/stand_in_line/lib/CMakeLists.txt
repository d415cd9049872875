# lineup::stand_in_line_core: the stand-in-line behaviour as a plain state machine (no DDS).
add_library(lineup_stand_in_line_core STATIC src/behavior.cpp)
add_library(lineup::stand_in_line_core ALIAS lineup_stand_in_line_core)
target_include_directories(lineup_stand_in_line_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(lineup_stand_in_line_core PUBLIC cxx_std_20)
target_link_libraries(lineup_stand_in_line_core PUBLIC lineup::line_model)
lineup_set_warnings(lineup_stand_in_line_core)
