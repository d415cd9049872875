# Localisation (issue 5, part A): the MCL library on synthetic maps, and the localizer component
# in the simulator. Domains 160..169.
add_executable(lineup_localization_tests mcl_test.cpp)
target_link_libraries(lineup_localization_tests PRIVATE lineup_catch_main lineup::localization)
target_include_directories(lineup_localization_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
lineup_set_warnings(lineup_localization_tests)
add_test(NAME lineup_localization_tests COMMAND lineup_localization_tests)
set_tests_properties(lineup_localization_tests PROPERTIES TIMEOUT 60)
