# Tests of the stereo people detector (lineup::people_detection) on rendered stereo pairs.
add_executable(lineup_people_detection_tests detector_test.cpp)
target_link_libraries(lineup_people_detection_tests PRIVATE lineup_catch_main
                                                            lineup::people_detection
                                                            lineup::sim_render)
# furnished_room.hpp (header only: the bench's rooms) from the detection benches' common folder.
target_include_directories(lineup_people_detection_tests PRIVATE ${PROJECT_SOURCE_DIR}/test/sim_render
                                                                 ${PROJECT_SOURCE_DIR}/test/bench/detection_common)
if(COMMAND lineup_set_warnings)
  lineup_set_warnings(lineup_people_detection_tests)
endif()
add_test(NAME lineup_people_detection_tests COMMAND lineup_people_detection_tests)
set_tests_properties(lineup_people_detection_tests PROPERTIES TIMEOUT 120)
