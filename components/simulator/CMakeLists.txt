lineup_add_component(simulator SOURCES simulator.cpp LIBRARIES lineup::sim lineup::sim_render)
target_compile_definitions(lineup_component_simulator PRIVATE LINEUP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
