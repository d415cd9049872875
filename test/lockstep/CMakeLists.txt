# Deterministic lockstep (issue 3): the SDK's executor quiescence, and a host with the
# simulator (lockstep: true), base_driver, stereo_camera and a sensor-driven test component
# (lockstep_determinism.sh, run by hand: not yet reliable). Domains 201-202.
add_library(fixture_lockstep_wanderer MODULE wanderer.cpp)
target_link_libraries(fixture_lockstep_wanderer PRIVATE lineup::core)
set_target_properties(fixture_lockstep_wanderer PROPERTIES OUTPUT_NAME lineup_fixture_lockstep_wanderer
                                                           LIBRARY_OUTPUT_DIRECTORY "${LINEUP_BUILD_COMPONENT_DIR}")

lineup_catch_test(lineup_quiescence_tests 201 quiescence_test.cpp)
target_include_directories(lineup_quiescence_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# The end-to-end determinism check is NOT in ctest: its two traces still differ now and then
# (docs/components/simulator.md, "Lockstep"). Run it by hand:
#   LINEUP_DOMAIN=202 test/lockstep/lockstep_determinism.sh build/apps/lineup_host/lineup_host \
#     build/apps/lineup/lineup $PWD/test/lockstep/scenarios/wander.yaml [loaded]   (absolute: a
#     relative scenario path is taken against config/)
add_custom_target(lineup_lockstep_fixtures ALL DEPENDS fixture_lockstep_wanderer)

# Traces from the host: trace_dir gives the CSV and PNG when the host stops on SIGINT.
add_test(NAME sim_trace_on_sigint
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/trace_on_sigint.sh $<TARGET_FILE:lineup_host>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/wander.yaml)
lineup_test_env(sim_trace_on_sigint 203)
set_tests_properties(sim_trace_on_sigint PROPERTIES TIMEOUT 60)
