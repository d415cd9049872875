# The errand trial suite (issue 6): seeded trials of the whole coffee errand in simulation, each
# a lineup_host process, judged against ground truth. Run by hand for the numbers:
#   build/test/bench/errand_trials/lineup_bench_errand_trials --trials 200 --modes both
add_executable(lineup_bench_errand_trials errand_trials.cpp)
target_include_directories(lineup_bench_errand_trials PRIVATE ${PROJECT_SOURCE_DIR}/test)
target_link_libraries(lineup_bench_errand_trials PRIVATE lineup::core lineup::map lineup::line_model CLI11::CLI11 yaml-cpp)
target_compile_definitions(lineup_bench_errand_trials PRIVATE
  LINEUP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LINEUP_HOST_EXE="$<TARGET_FILE:lineup_host>")
add_dependencies(lineup_bench_errand_trials lineup_host)
lineup_set_warnings(lineup_bench_errand_trials)

# The small fast subset in ctest: one whole errand (empty counter) through the full pipeline,
# judged against ground truth; fails unless it succeeds. 10.3 s here (ctest, 2026-12-24).
add_test(NAME errand_trial_smoke
         COMMAND lineup_bench_errand_trials --trials 1 --families empty --require-success
                 --wall-limit-s 900 --first-domain 225 --out ${CMAKE_CURRENT_BINARY_DIR}/smoke)
lineup_test_env(errand_trial_smoke 225)
set_tests_properties(errand_trial_smoke PROPERTIES TIMEOUT 1000)
