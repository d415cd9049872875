# Time per frame of the stereo people detector, by stage (issue 4). Run it by hand for numbers
# (`lineup_bench_detection_speed --help`); the ctest smoke run (--quick) only checks that it runs
# and finds people, never timing.
find_package(OpenCV REQUIRED COMPONENTS core)
add_executable(lineup_bench_detection_speed detection_speed.cpp)
target_include_directories(lineup_bench_detection_speed PRIVATE ${PROJECT_SOURCE_DIR}/test/sim_render)
target_link_libraries(lineup_bench_detection_speed PRIVATE lineup_bench_detection_common
                                                           CLI11::CLI11 opencv_core)
if(COMMAND lineup_set_warnings)
  lineup_set_warnings(lineup_bench_detection_speed)
endif()
add_test(NAME bench_detection_speed_smoke COMMAND lineup_bench_detection_speed --quick)
set_tests_properties(bench_detection_speed_smoke PROPERTIES TIMEOUT 120)
