# Accuracy of the stereo people detector in the simulator, beside PCL's people module (issue 4).
# Run it by hand for numbers (`lineup_bench_detection_accuracy --help`); the ctest smoke run
# (--quick, a tiny grid) only checks that it runs, detects people and writes its files.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(lineup_bench_detection_accuracy detection_accuracy.cpp plot.cpp)
target_include_directories(lineup_bench_detection_accuracy PRIVATE ${PROJECT_SOURCE_DIR}/test/sim_render)
target_link_libraries(lineup_bench_detection_accuracy PRIVATE lineup_bench_detection_common
                                                              CLI11::CLI11 opencv_core
                                                              opencv_imgproc opencv_imgcodecs)
if(COMMAND lineup_set_warnings)
  lineup_set_warnings(lineup_bench_detection_accuracy)
endif()
add_test(NAME bench_detection_accuracy_smoke
         COMMAND lineup_bench_detection_accuracy --quick --out ${CMAKE_CURRENT_BINARY_DIR}/smoke)
set_tests_properties(bench_detection_accuracy_smoke PROPERTIES TIMEOUT 180)
