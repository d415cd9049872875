# Tests of the simulator's world (lineup_sim): plain library tests, no DDS.
add_executable(lineup_sim_tests
  kinematics_test.cpp
  line_test.cpp
  map_test.cpp
  sensors_test.cpp
  world_test.cpp
)
target_link_libraries(lineup_sim_tests PRIVATE lineup_sim lineup_catch_main)
target_include_directories(lineup_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(lineup_sim_tests PRIVATE LINEUP_SIM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
lineup_set_warnings(lineup_sim_tests)
add_test(NAME lineup_sim_tests COMMAND lineup_sim_tests)
