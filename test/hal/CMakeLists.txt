# HAL and simulator slice (issue 3): the base safety layer, the backend registry, and the
# simulator + base driver in one in-process host. Domains 100..102.
lineup_catch_test(lineup_hal_tests 100 base_safety_test.cpp registry_test.cpp sim_speech_test.cpp)
target_link_libraries(lineup_hal_tests PRIVATE lineup::hal)
target_include_directories(lineup_hal_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

lineup_catch_test(lineup_hal_sim_tests 101 sim_base_test.cpp)
target_include_directories(lineup_hal_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(lineup_hal_sim_tests lineup_component_simulator lineup_component_base_driver)
set_tests_properties(lineup_hal_sim_tests PROPERTIES TIMEOUT 60)

# The deployment file runs as shipped.
add_test(NAME hal_sim_base_deployment
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sim_base_deployment.sh $<TARGET_FILE:lineup_host> $<TARGET_FILE:lineup>
                 ${PROJECT_SOURCE_DIR}/config/deployments/sim_base.yaml)
lineup_test_env(hal_sim_base_deployment 102)
set_tests_properties(hal_sim_base_deployment PROPERTIES TIMEOUT 90)
target_compile_definitions(lineup_hal_sim_tests PRIVATE LINEUP_TEST_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
