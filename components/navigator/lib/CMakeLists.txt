# lineup::navigation: costmap, global planner, local controller and the navigator's goal logic
# (issue 5), a plain library on lineup::map: no DDS.
add_library(lineup_navigation STATIC
  src/attention.cpp
  src/costmap.cpp
  src/planner.cpp
  src/controller.cpp
  src/navigator.cpp)
add_library(lineup::navigation ALIAS lineup_navigation)
target_include_directories(lineup_navigation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(lineup_navigation PUBLIC cxx_std_20)
target_link_libraries(lineup_navigation PUBLIC lineup::map)
set_target_properties(lineup_navigation PROPERTIES POSITION_INDEPENDENT_CODE ON)
lineup_set_warnings(lineup_navigation)
