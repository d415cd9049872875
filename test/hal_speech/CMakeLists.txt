# Speech on espeak-ng (issue 7): WAV output, no audio device. Domains 230..231.
lineup_catch_test(lineup_hal_espeak_tests 230 espeak_test.cpp)
target_link_libraries(lineup_hal_espeak_tests PRIVATE lineup_hal_espeak_core)
target_include_directories(lineup_hal_espeak_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(lineup_hal_espeak_tests lineup_component_speech)
set_tests_properties(lineup_hal_espeak_tests PROPERTIES TIMEOUT 120)
