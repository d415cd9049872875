# Cup detector cost per frame; the ctest is a short smoke run (no timing asserted).
find_package(OpenCV REQUIRED COMPONENTS core)
add_executable(lineup_bench_cup_detector bench_cup_detector.cpp)
target_link_libraries(lineup_bench_cup_detector PRIVATE lineup::cup_detection lineup::sim_render opencv_core CLI11::CLI11)
target_include_directories(lineup_bench_cup_detector SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
lineup_set_warnings(lineup_bench_cup_detector)
add_test(NAME bench_cup_detector_smoke COMMAND lineup_bench_cup_detector --frames 10)
