# The line model and the stand_in_line behaviour (issue 6). DDS domains 180-189.
add_executable(lineup_line_model_tests line_model_test.cpp)
target_link_libraries(lineup_line_model_tests PRIVATE lineup_catch_main lineup::line_model)
target_compile_definitions(lineup_line_model_tests PRIVATE LINEUP_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
lineup_set_warnings(lineup_line_model_tests)
add_test(NAME lineup_line_model_tests COMMAND lineup_line_model_tests)
