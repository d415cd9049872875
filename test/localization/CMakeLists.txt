# Localisation (issue 5, part A): the MCL library on synthetic maps, and the localizer component
# in the simulator. Domains 160..169.
add_executable(lineup_localization_tests mcl_test.cpp)
target_link_libraries(lineup_localization_tests PRIVATE lineup_catch_main lineup::localization)
target_include_directories(lineup_localization_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
lineup_set_warnings(lineup_localization_tests)
add_test(NAME lineup_localization_tests COMMAND lineup_localization_tests)
set_tests_properties(lineup_localization_tests PROPERTIES TIMEOUT 60)

# The filter on the simulator's world in process (no DDS): the localized flag while turning.
add_executable(lineup_localization_sim_world_tests turn_in_place_test.cpp)
target_link_libraries(lineup_localization_sim_world_tests PRIVATE lineup_catch_main lineup::localization lineup::sim)
target_include_directories(lineup_localization_sim_world_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(lineup_localization_sim_world_tests PRIVATE
  LINEUP_TEST_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
lineup_set_warnings(lineup_localization_sim_world_tests)
add_test(NAME lineup_localization_sim_world_tests COMMAND lineup_localization_sim_world_tests)
set_tests_properties(lineup_localization_sim_world_tests PROPERTIES TIMEOUT 60)

lineup_catch_test(lineup_localizer_sim_tests 160 localizer_sim_test.cpp)
target_include_directories(lineup_localizer_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(lineup_localizer_sim_tests PRIVATE lineup::map)
target_compile_definitions(lineup_localizer_sim_tests PRIVATE LINEUP_TEST_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
add_dependencies(lineup_localizer_sim_tests lineup_component_simulator lineup_component_base_driver
                                            lineup_component_localizer)
set_tests_properties(lineup_localizer_sim_tests PROPERTIES TIMEOUT 60)
