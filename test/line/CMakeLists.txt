# The line model and the stand_in_line behaviour (issue 6). DDS domains 180-189.
add_executable(lineup_line_model_tests line_model_test.cpp)
target_link_libraries(lineup_line_model_tests PRIVATE lineup_catch_main lineup::line_model)
target_compile_definitions(lineup_line_model_tests PRIVATE LINEUP_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
lineup_set_warnings(lineup_line_model_tests)
add_test(NAME lineup_line_model_tests COMMAND lineup_line_model_tests)

# Test-only stand-in for the people detector (see support/fake_detector.hpp).
add_library(lineup_test_fake_detector STATIC support/fake_detector.cpp)
target_include_directories(lineup_test_fake_detector PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lineup_test_fake_detector PUBLIC lineup::stand_in_line_core)
lineup_set_warnings(lineup_test_fake_detector)

add_executable(lineup_line_behavior_tests behavior_test.cpp)
target_link_libraries(lineup_line_behavior_tests PRIVATE lineup_catch_main lineup_test_fake_detector)
lineup_set_warnings(lineup_line_behavior_tests)
add_test(NAME lineup_line_behavior_tests COMMAND lineup_line_behavior_tests)
set_tests_properties(lineup_line_behavior_tests PROPERTIES TIMEOUT 60)

# TEST-ONLY plugins for the integration test (not installed): a noisy ground-truth people detector
# and a dead-reckoning nav/pose, until people_detector and the localiser are in the tree.
foreach(plugin fake_people_detector dead_reckoning)
  add_library(fixture_${plugin} MODULE plugins/${plugin}.cpp)
  target_link_libraries(fixture_${plugin} PRIVATE lineup::core lineup_test_fake_detector)
  target_include_directories(fixture_${plugin} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(fixture_${plugin} PROPERTIES OUTPUT_NAME lineup_${plugin}
                        LIBRARY_OUTPUT_DIRECTORY "${LINEUP_BUILD_COMPONENT_DIR}")
  lineup_set_warnings(fixture_${plugin})
endforeach()

# stand_in_line in the simulator over DDS: line_of_3 (domain 180) and late_joiner (domain 181);
# its configuration errors (domain 182).
add_executable(lineup_line_sim_tests stand_in_line_sim_test.cpp)
target_link_libraries(lineup_line_sim_tests PRIVATE lineup_catch_main lineup::core lineup::line_model)
target_include_directories(lineup_line_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
lineup_set_warnings(lineup_line_sim_tests)
target_compile_definitions(lineup_line_sim_tests PRIVATE LINEUP_TEST_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
add_dependencies(lineup_line_sim_tests lineup_component_simulator lineup_component_base_driver
                 lineup_component_head_driver lineup_component_stand_in_line fixture_fake_people_detector
                 fixture_dead_reckoning)
foreach(case line_of_3:180 late_joiner:181 config:182)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 scenario)
  list(GET parts 1 dom)
  add_test(NAME lineup_line_sim_${scenario} COMMAND lineup_line_sim_tests "[${scenario}]")
  lineup_test_env(lineup_line_sim_${scenario} ${dom})
  set_tests_properties(lineup_line_sim_${scenario} PROPERTIES TIMEOUT 90)
endforeach()
