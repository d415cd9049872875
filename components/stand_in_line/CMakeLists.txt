# stand_in_line (issue 6): the behaviour (lib/, plain) and its component adapter.
add_subdirectory(lib)
lineup_add_component(stand_in_line SOURCES stand_in_line.cpp LIBRARIES lineup::stand_in_line_core)
target_compile_definitions(lineup_component_stand_in_line PRIVATE LINEUP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
