lineup_add_component(base_driver SOURCES base_driver.cpp LIBRARIES lineup::hal)
