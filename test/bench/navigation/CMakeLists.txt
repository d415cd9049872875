# Navigation benchmark (issue 5): planning time, localisation error, time to goal against the
# straight-line bound, success and bumps over seeded runs, with the MCL localiser in the loop.
# Run it by hand for numbers (`lineup_bench_navigation --help`); the ctest is a smoke run
# (--quick: one short leg), never timing.
add_executable(lineup_bench_navigation bench_navigation.cpp)
target_link_libraries(lineup_bench_navigation PRIVATE lineup::navigation lineup::localization lineup::sim CLI11::CLI11)
target_include_directories(lineup_bench_navigation PRIVATE ${PROJECT_SOURCE_DIR}/test/localization ${PROJECT_SOURCE_DIR}/test/bench)
target_compile_definitions(lineup_bench_navigation PRIVATE
  LINEUP_BENCH_SCENARIO="${PROJECT_SOURCE_DIR}/test/navigation/scenarios/nav_seed1.yaml")
lineup_set_warnings(lineup_bench_navigation)
add_test(NAME bench_navigation_smoke COMMAND lineup_bench_navigation --quick)
set_tests_properties(bench_navigation_smoke PROPERTIES TIMEOUT 90)
