# Deterministic lockstep (issue 3): the SDK's executor quiescence, and a host with the
# simulator (lockstep: true), base_driver, stereo_camera and a sensor-driven test component
# that gives byte-identical traces in two runs, the second on a loaded machine. Domains 201-202.
add_library(fixture_lockstep_wanderer MODULE wanderer.cpp)
target_link_libraries(fixture_lockstep_wanderer PRIVATE lineup::core)
set_target_properties(fixture_lockstep_wanderer PROPERTIES OUTPUT_NAME lineup_fixture_lockstep_wanderer
                                                           LIBRARY_OUTPUT_DIRECTORY "${LINEUP_BUILD_COMPONENT_DIR}")

lineup_catch_test(lineup_quiescence_tests 201 quiescence_test.cpp)
target_include_directories(lineup_quiescence_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

add_test(NAME lockstep_determinism
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lockstep_determinism.sh $<TARGET_FILE:lineup_host> $<TARGET_FILE:lineup>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/wander.yaml)
lineup_test_env(lockstep_determinism 202)
set_tests_properties(lockstep_determinism PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
add_custom_target(lineup_lockstep_fixtures ALL DEPENDS fixture_lockstep_wanderer)
