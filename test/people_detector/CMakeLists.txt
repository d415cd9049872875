# The people_detector component (issue 4, part A): robot frame and tracking, frame checks,
# robustness on rendered scenes, `lineup detect`, and the vision slice in one lineup_host
# process. Domains 140..149 (only 141 is used: the host test).
set(LINEUP_PD_WORK_DIR ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${LINEUP_PD_WORK_DIR})

add_executable(lineup_people_detector_tests robot_frame_test.cpp frame_input_test.cpp
                                            robustness_test.cpp)
target_link_libraries(lineup_people_detector_tests PRIVATE lineup_catch_main
                      lineup::people_robot_frame lineup_people_frame_input lineup::sim_render
                      lineup::people_detector_params)
target_include_directories(lineup_people_detector_tests PRIVATE ${PROJECT_SOURCE_DIR}/test/sim_render)
lineup_set_warnings(lineup_people_detector_tests)
add_test(NAME lineup_people_detector_tests COMMAND lineup_people_detector_tests)
set_tests_properties(lineup_people_detector_tests PROPERTIES TIMEOUT 180)

find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
add_executable(lineup_detect_cli_tests detect_cli_test.cpp)
target_link_libraries(lineup_detect_cli_tests PRIVATE lineup_catch_main lineup::sim_render yaml-cpp
                      opencv_core opencv_imgcodecs opencv_imgproc)
target_include_directories(lineup_detect_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/test/sim_render)
target_compile_definitions(lineup_detect_cli_tests PRIVATE LINEUP_CLI_BIN="$<TARGET_FILE:lineup>"
                           LINEUP_TEST_WORK_DIR="${LINEUP_PD_WORK_DIR}")
add_dependencies(lineup_detect_cli_tests lineup)
lineup_set_warnings(lineup_detect_cli_tests)
add_test(NAME lineup_detect_cli_tests COMMAND lineup_detect_cli_tests)
set_tests_properties(lineup_detect_cli_tests PROPERTIES TIMEOUT 120)

lineup_catch_test(lineup_people_detector_sim_tests 141 people_detector_sim_test.cpp)
target_include_directories(lineup_people_detector_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(lineup_people_detector_sim_tests PRIVATE
  LINEUP_HOST_BIN="$<TARGET_FILE:lineup_host>"
  LINEUP_TEST_DEPLOYMENT="${CMAKE_CURRENT_SOURCE_DIR}/sim_vision_test.yaml"
  LINEUP_TEST_WORK_DIR="${LINEUP_PD_WORK_DIR}")
add_dependencies(lineup_people_detector_sim_tests lineup_host lineup_component_simulator
                 lineup_component_head_driver lineup_component_stereo_camera
                 lineup_component_people_detector)
set_tests_properties(lineup_people_detector_sim_tests PROPERTIES TIMEOUT 90)

# The shipped deployment runs and shows people (domain 142).
add_test(NAME people_sim_vision_deployment
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sim_vision_deployment.sh $<TARGET_FILE:lineup_host> $<TARGET_FILE:lineup>
                 ${PROJECT_SOURCE_DIR}/config/deployments/sim_vision.yaml)
lineup_test_env(people_sim_vision_deployment 142)
set_tests_properties(people_sim_vision_deployment PROPERTIES TIMEOUT 90)

# The component alone in an in-process host, fed good and malformed frames (domain 143).
lineup_catch_test(lineup_people_detector_component_tests 143 people_detector_component_test.cpp)
target_include_directories(lineup_people_detector_component_tests PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/.. ${PROJECT_SOURCE_DIR}/test/sim_render)
target_link_libraries(lineup_people_detector_component_tests PRIVATE lineup::sim_render)
add_dependencies(lineup_people_detector_component_tests lineup_component_people_detector)
set_tests_properties(lineup_people_detector_component_tests PROPERTIES TIMEOUT 150)
