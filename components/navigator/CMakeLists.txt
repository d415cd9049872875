# The navigator (issue 5): the plain library, and the component adapter over it.
add_subdirectory(lib)
lineup_add_component(navigator SOURCES navigator.cpp LIBRARIES lineup::navigation)
target_compile_definitions(lineup_component_navigator PRIVATE LINEUP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
