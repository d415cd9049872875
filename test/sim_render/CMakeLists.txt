# Tests of the simulator's camera renderer (lineup::sim_render). OpenCV's StereoSGBM checks that
# the rendered pair gives the rendered depth.
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
add_executable(lineup_sim_render_tests
  camera_test.cpp
  scene_test.cpp
  stereo_renderer_test.cpp
  stereo_matching_test.cpp
  cup_holder_test.cpp
  render_golden_test.cpp)
target_link_libraries(lineup_sim_render_tests PRIVATE lineup_catch_main lineup::sim_render
                                                      opencv_core opencv_calib3d)
if(COMMAND lineup_set_warnings)
  lineup_set_warnings(lineup_sim_render_tests)
endif()
add_test(NAME lineup_sim_render_tests COMMAND lineup_sim_render_tests)
set_tests_properties(lineup_sim_render_tests PROPERTIES TIMEOUT 120)
