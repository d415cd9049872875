# Navigation (issue 5, part B): the plain library (costmap, planner, controller, goal logic),
# drive_mux's and the navigator's components, and navigation in the simulator. Domains 170..179.
add_executable(lineup_navigation_tests planner_test.cpp controller_test.cpp navigator_test.cpp attention_test.cpp)
target_link_libraries(lineup_navigation_tests PRIVATE lineup_catch_main lineup::navigation)
target_compile_definitions(lineup_navigation_tests PRIVATE LINEUP_TEST_MAP_DIR="${PROJECT_SOURCE_DIR}/config/maps")
lineup_set_warnings(lineup_navigation_tests)
add_test(NAME lineup_navigation_tests COMMAND lineup_navigation_tests)
set_tests_properties(lineup_navigation_tests PROPERTIES TIMEOUT 90)

add_executable(lineup_drive_mux_tests drive_mux_test.cpp)
target_link_libraries(lineup_drive_mux_tests PRIVATE lineup_catch_main)
target_include_directories(lineup_drive_mux_tests PRIVATE ${PROJECT_SOURCE_DIR}/components/drive_mux)
lineup_set_warnings(lineup_drive_mux_tests)
add_test(NAME lineup_drive_mux_tests COMMAND lineup_drive_mux_tests)

lineup_catch_test(lineup_nav_sim_tests 171 nav_sim_test.cpp)
target_link_libraries(lineup_nav_sim_tests PRIVATE lineup::map)
target_include_directories(lineup_nav_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(lineup_nav_sim_tests PRIVATE LINEUP_TEST_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
add_dependencies(lineup_nav_sim_tests lineup_component_simulator lineup_component_base_driver lineup_component_navigator
                                      lineup_component_drive_mux lineup_component_localizer)
set_tests_properties(lineup_nav_sim_tests PROPERTIES TIMEOUT 90)

lineup_catch_test(lineup_drive_mux_component_tests 172 drive_mux_component_test.cpp)
target_include_directories(lineup_drive_mux_component_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(lineup_drive_mux_component_tests lineup_component_drive_mux)
set_tests_properties(lineup_drive_mux_component_tests PROPERTIES TIMEOUT 60)
