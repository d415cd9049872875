# The cup detector (issue 6): the change-detection library and its component.
add_subdirectory(lib)
lineup_add_component(cup_detector SOURCES cup_detector.cpp LIBRARIES lineup::cup_detection)
