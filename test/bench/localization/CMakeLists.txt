# Localisation benchmark (issue 5): MCL error against the simulator's ground truth over a seeded
# batch of drives, convergence time from an offset start, and time per update. Run it by hand for
# numbers (`lineup_bench_localization --help`); the ctest is a smoke run (--quick), no timing.
add_executable(lineup_bench_localization bench_localization.cpp)
target_link_libraries(lineup_bench_localization PRIVATE lineup::localization lineup::sim CLI11::CLI11)
target_include_directories(lineup_bench_localization PRIVATE ${PROJECT_SOURCE_DIR}/test/localization ${PROJECT_SOURCE_DIR}/test/bench)
target_compile_definitions(lineup_bench_localization PRIVATE LINEUP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
lineup_set_warnings(lineup_bench_localization)
add_test(NAME bench_localization_smoke COMMAND lineup_bench_localization --quick)
set_tests_properties(bench_localization_smoke PROPERTIES TIMEOUT 60)
