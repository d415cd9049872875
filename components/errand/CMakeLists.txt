# The coffee errand (issue 6): the state machine library and its component.
add_subdirectory(lib)
lineup_add_component(errand SOURCES errand.cpp LIBRARIES lineup::errand)
target_compile_definitions(lineup_component_errand PRIVATE LINEUP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
