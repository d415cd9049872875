# Real device backends against their emulators (issue 7, serial part). Domains 210..219.
lineup_catch_test(lineup_hal_ptu_tests 210 ptu_protocol_test.cpp ptu_device_test.cpp)
target_link_libraries(lineup_hal_ptu_tests PRIVATE lineup_hal_ptu_emulator)
target_include_directories(lineup_hal_ptu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
set_tests_properties(lineup_hal_ptu_tests PROPERTIES TIMEOUT 120)

lineup_catch_test(lineup_hal_rwi_tests 211 rwi_protocol_test.cpp rwi_device_test.cpp)
target_link_libraries(lineup_hal_rwi_tests PRIVATE lineup_hal_rwi_emulator)
target_include_directories(lineup_hal_rwi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
set_tests_properties(lineup_hal_rwi_tests PROPERTIES TIMEOUT 120)

lineup_catch_test(lineup_hal_drivers_on_emulators_tests 212 drivers_on_emulators_test.cpp)
target_link_libraries(lineup_hal_drivers_on_emulators_tests PRIVATE lineup_hal_ptu_emulator lineup_hal_rwi_emulator
                      lineup::hal_ptu lineup::hal_rwi lineup::hal_espeak lineup::hal_camera yaml-cpp)
# The backend libraries register their backends when loaded (the robot.yaml check looks them up).
target_link_options(lineup_hal_drivers_on_emulators_tests PRIVATE LINKER:--no-as-needed)
target_include_directories(lineup_hal_drivers_on_emulators_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(lineup_hal_drivers_on_emulators_tests lineup_component_head_driver lineup_component_base_driver)
set_tests_properties(lineup_hal_drivers_on_emulators_tests PROPERTIES TIMEOUT 120)

lineup_catch_test(lineup_hal_device_fuzz_tests 213 fuzz_test.cpp)
target_link_libraries(lineup_hal_device_fuzz_tests PRIVATE lineup_hal_ptu_core lineup_hal_rwi_core)
set_tests_properties(lineup_hal_device_fuzz_tests PROPERTIES TIMEOUT 60)
target_compile_definitions(lineup_hal_drivers_on_emulators_tests PRIVATE LINEUP_TEST_ROBOT_YAML="${PROJECT_SOURCE_DIR}/config/robot.yaml")

# The emulator executables: start, print the pty, answer a probe, exit 0 on SIGTERM.
add_test(NAME hal_ptu_emulator_tool
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/emulator_tool.sh $<TARGET_FILE:lineup_ptu_emulator> "ED FT PR " "\\* 185\\.1428")
add_test(NAME hal_rwi_emulator_tool
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/emulator_tool.sh $<TARGET_FILE:lineup_rwi_emulator> "SD 2\\rSP 10\\r" "CLK [0-9a-f]{8}")
set_tests_properties(hal_ptu_emulator_tool hal_rwi_emulator_tool PROPERTIES TIMEOUT 30)
