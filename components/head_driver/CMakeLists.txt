lineup_add_component(head_driver SOURCES head_driver.cpp LIBRARIES lineup::hal)
