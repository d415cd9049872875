# Navigation (issue 5, part B): the plain library (costmap, planner, controller, goal logic),
# drive_mux's and the navigator's components, and navigation in the simulator. Domains 170..179.
add_executable(lineup_navigation_tests planner_test.cpp controller_test.cpp navigator_test.cpp)
target_link_libraries(lineup_navigation_tests PRIVATE lineup_catch_main lineup::navigation)
target_compile_definitions(lineup_navigation_tests PRIVATE LINEUP_TEST_MAP_DIR="${PROJECT_SOURCE_DIR}/config/maps")
lineup_set_warnings(lineup_navigation_tests)
add_test(NAME lineup_navigation_tests COMMAND lineup_navigation_tests)
set_tests_properties(lineup_navigation_tests PROPERTIES TIMEOUT 90)
