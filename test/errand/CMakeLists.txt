# The coffee errand and the cup detector (issue 6). Domains 190..199.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

# The state machine against scripted inputs (no DDS).
add_executable(lineup_errand_tests errand_test.cpp)
target_link_libraries(lineup_errand_tests PRIVATE lineup_catch_main lineup::errand)
lineup_set_warnings(lineup_errand_tests)
add_test(NAME lineup_errand_tests COMMAND lineup_errand_tests)

# The cup detector on synthetic images (no DDS).
add_executable(lineup_cup_detection_tests cup_detector_test.cpp)
target_link_libraries(lineup_cup_detection_tests PRIVATE lineup_catch_main lineup::cup_detection
                                                         lineup::sim_render opencv_core opencv_imgproc)
target_include_directories(lineup_cup_detection_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
lineup_set_warnings(lineup_cup_detection_tests)
add_test(NAME lineup_cup_detection_tests COMMAND lineup_cup_detection_tests)
set_tests_properties(lineup_cup_detection_tests PROPERTIES TIMEOUT 120)

# The errand component in a host with the speech component and scripted peers, over DDS.
lineup_catch_test(lineup_errand_dds_tests 190 errand_dds_test.cpp)
target_include_directories(lineup_errand_dds_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(lineup_errand_dds_tests lineup_component_errand lineup_component_speech)
set_tests_properties(lineup_errand_dds_tests PROPERTIES TIMEOUT 90)

# The `lineup` tool's order / errand commands against the errand component.
lineup_catch_test(lineup_errand_cli_tests 191 errand_cli_test.cpp)
target_include_directories(lineup_errand_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(lineup_errand_cli_tests PRIVATE LINEUP_TOOL="$<TARGET_FILE:lineup>")
add_dependencies(lineup_errand_cli_tests lineup lineup_component_errand lineup_component_speech)
set_tests_properties(lineup_errand_cli_tests PROPERTIES TIMEOUT 120)

# The cup_detector component over DDS, fed with rendered holder images.
lineup_catch_test(lineup_cup_detector_dds_tests 192 cup_detector_dds_test.cpp)
target_include_directories(lineup_cup_detector_dds_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(lineup_cup_detector_dds_tests PRIVATE lineup::sim_render)
add_dependencies(lineup_cup_detector_dds_tests lineup_component_cup_detector)
set_tests_properties(lineup_cup_detector_dds_tests PROPERTIES TIMEOUT 90)
target_compile_definitions(lineup_errand_dds_tests PRIVATE LINEUP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

# The main job as shipped (config/sim_coffee.yaml, quick start 1 without set-up and build): the
# whole errand delivers. The trial runner sets its own lockstep, so only this runs the deployment
# file as it is (it once free-ran and outran the components on a fast machine).
add_test(NAME main_job_sim_coffee
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/main_job.sh $<TARGET_FILE:lineup_host> $<TARGET_FILE:lineup>
                 ${PROJECT_SOURCE_DIR}/config/sim_coffee.yaml)
lineup_test_env(main_job_sim_coffee 193)
set_tests_properties(main_job_sim_coffee PROPERTIES TIMEOUT 700)
