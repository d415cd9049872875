# Localisation (issue 5, part A): the plain MCL library and the component around it.
add_subdirectory(lib)
lineup_add_component(localizer SOURCES localizer.cpp LIBRARIES lineup::localization)
target_compile_definitions(lineup_component_localizer PRIVATE LINEUP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
