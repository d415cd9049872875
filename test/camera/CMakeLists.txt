# Cameras in simulation, end to end (issue 3): the simulator renders the stereo pair, the
# stereo_camera driver (backend: sim) publishes camera/stereo; OpenCV StereoSGBM on the received
# frames finds the depth of a person in view. Domain 121. OpenCV's calib3d is linked only here.
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
lineup_catch_test(lineup_camera_sim_tests 121 stereo_camera_sim_test.cpp)
target_include_directories(lineup_camera_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(lineup_camera_sim_tests PRIVATE opencv_core opencv_calib3d)
target_compile_definitions(lineup_camera_sim_tests PRIVATE LINEUP_TEST_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
add_dependencies(lineup_camera_sim_tests lineup_component_simulator lineup_component_stereo_camera)
set_tests_properties(lineup_camera_sim_tests PROPERTIES TIMEOUT 60)

# The cup-holder camera in simulation: the simulator renders sim/cup/image, cup_camera (backend:
# sim) publishes cup/image; the order through the speech driver brings the cup. Domain 200.
lineup_catch_test(lineup_cup_camera_sim_tests 200 cup_camera_sim_test.cpp)
target_include_directories(lineup_cup_camera_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(lineup_cup_camera_sim_tests PRIVATE LINEUP_TEST_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
add_dependencies(lineup_cup_camera_sim_tests lineup_component_simulator lineup_component_cup_camera lineup_component_speech)
set_tests_properties(lineup_cup_camera_sim_tests PROPERTIES TIMEOUT 60)
