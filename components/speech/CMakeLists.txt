lineup_add_component(speech SOURCES speech.cpp LIBRARIES lineup::hal lineup::hal_espeak)
# The espeak backend library registers itself when loaded: keep it linked though no symbol is used.
target_link_options(lineup_component_speech PRIVATE LINKER:--no-as-needed)
