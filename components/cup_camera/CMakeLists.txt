lineup_add_component(cup_camera SOURCES cup_camera.cpp LIBRARIES lineup::hal)
