lineup_add_component(speech SOURCES speech.cpp LIBRARIES lineup::hal)
