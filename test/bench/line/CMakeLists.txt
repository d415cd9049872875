# stand_in_line trials in the simulator's world (closed loop, no DDS, TEST-ONLY fake detector).
# Run it by hand for numbers (`lineup_bench_line --help`); the ctest is a smoke run (--quick).
add_executable(lineup_bench_line bench_line.cpp)
target_link_libraries(lineup_bench_line PRIVATE lineup::sim lineup_test_fake_detector CLI11::CLI11)
target_include_directories(lineup_bench_line PRIVATE ${PROJECT_SOURCE_DIR}/test/line)
target_compile_definitions(lineup_bench_line PRIVATE LINEUP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
lineup_set_warnings(lineup_bench_line)
add_test(NAME bench_line_smoke COMMAND lineup_bench_line --quick)
set_tests_properties(bench_line_smoke PROPERTIES TIMEOUT 60)
