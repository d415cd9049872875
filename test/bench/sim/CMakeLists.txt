# Simulator benchmark: render time of one stereo pair and the real-time factor of the standard
# scenario (config/scenarios/line_of_3.yaml). Run it by hand for numbers (`lineup_bench_sim
# --help`); the ctest only checks that it runs (--quick), never timing.
add_executable(lineup_bench_sim bench_sim.cpp)
target_link_libraries(lineup_bench_sim PRIVATE lineup::sim lineup::sim_render)
target_compile_definitions(lineup_bench_sim PRIVATE LINEUP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
lineup_set_warnings(lineup_bench_sim)
add_test(NAME bench_sim_smoke COMMAND lineup_bench_sim --quick)
set_tests_properties(bench_sim_smoke PROPERTIES TIMEOUT 120)
