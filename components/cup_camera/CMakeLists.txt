lineup_add_component(cup_camera SOURCES cup_camera.cpp LIBRARIES lineup::hal lineup::hal_camera)
# The camera backend library registers itself when loaded: keep it linked though no symbol is used.
target_link_options(lineup_component_cup_camera PRIVATE LINKER:--no-as-needed)
