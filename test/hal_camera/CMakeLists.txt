# Camera backends (issue 7): pairing, capture threads on fake sources, replay, calibration
# file and rectification, the v4l2 refusals. No camera needed. Domain 232; 205 and 206 below (no DDS in 206; Fast DDS takes domains 0..232).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
lineup_catch_test(lineup_hal_camera_tests 232 pairing_test.cpp capture_test.cpp backends_test.cpp)
target_link_libraries(lineup_hal_camera_tests PRIVATE lineup_hal_camera_core lineup::hal_camera opencv_core opencv_imgcodecs)
target_link_options(lineup_hal_camera_tests PRIVATE LINKER:--no-as-needed)
target_include_directories(lineup_hal_camera_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
set_tests_properties(lineup_hal_camera_tests PROPERTIES TIMEOUT 120)

# Stereo calibration on synthetic chessboards, and `lineup calibrate`.
lineup_catch_test(lineup_stereo_calibration_tests 206 stereo_calibration_test.cpp)
find_package(OpenCV REQUIRED COMPONENTS calib3d imgproc)
target_link_libraries(lineup_stereo_calibration_tests PRIVATE lineup_hal_camera_core opencv_core opencv_imgcodecs
                                                              opencv_imgproc opencv_calib3d)
target_include_directories(lineup_stereo_calibration_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(lineup_stereo_calibration_tests PRIVATE LINEUP_CLI="$<TARGET_FILE:lineup>")
add_dependencies(lineup_stereo_calibration_tests lineup)
set_tests_properties(lineup_stereo_calibration_tests PROPERTIES TIMEOUT 120)

# The camera components on the replay backends in a host (domain 205).
lineup_catch_test(lineup_camera_replay_tests 205 components_replay_test.cpp)
target_link_libraries(lineup_camera_replay_tests PRIVATE lineup_hal_camera_core opencv_core opencv_imgcodecs)
target_include_directories(lineup_camera_replay_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(lineup_camera_replay_tests lineup_component_cup_camera lineup_component_stereo_camera)
set_tests_properties(lineup_camera_replay_tests PROPERTIES TIMEOUT 60)

# The stereo camera on demand with the simulator's camera in a host (domain 207).
lineup_catch_test(lineup_camera_demand_tests 207 camera_demand_test.cpp)
target_include_directories(lineup_camera_demand_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(lineup_camera_demand_tests lineup_component_simulator lineup_component_stereo_camera lineup_component_cup_camera)
set_tests_properties(lineup_camera_demand_tests PROPERTIES TIMEOUT 90)

# Seeded random inputs for the camera and speech file loaders (no DDS, domain 206).
lineup_catch_test(lineup_hal_loader_fuzz_tests 206 loaders_fuzz_test.cpp)
target_link_libraries(lineup_hal_loader_fuzz_tests PRIVATE lineup_hal_camera_core lineup_hal_espeak_core opencv_core opencv_imgcodecs)
target_include_directories(lineup_hal_loader_fuzz_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
set_tests_properties(lineup_hal_loader_fuzz_tests PROPERTIES TIMEOUT 120)
