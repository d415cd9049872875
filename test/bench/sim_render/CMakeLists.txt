# Render-time benchmark of the simulated stereo pair. Run it by hand for numbers
# (`lineup_bench_sim_render --help`); the ctest only checks that it runs (--quick), never timing.
add_executable(lineup_bench_sim_render bench_sim_render.cpp)
target_link_libraries(lineup_bench_sim_render PRIVATE lineup::sim_render)
if(COMMAND lineup_set_warnings)
  lineup_set_warnings(lineup_bench_sim_render)
endif()
add_test(NAME bench_sim_render_smoke COMMAND lineup_bench_sim_render --quick)
set_tests_properties(bench_sim_render_smoke PROPERTIES TIMEOUT 120)
