lineup_add_component(stereo_camera SOURCES stereo_camera.cpp LIBRARIES lineup::hal)
