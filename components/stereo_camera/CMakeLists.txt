lineup_add_component(stereo_camera SOURCES stereo_camera.cpp LIBRARIES lineup::hal lineup::hal_camera)
# The camera backend library registers itself when loaded: keep it linked though no symbol is used.
target_link_options(lineup_component_stereo_camera PRIVATE LINKER:--no-as-needed)
