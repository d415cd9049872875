# Two small components that talk through the host: the framework's demo and test fixtures.
lineup_add_component(talker SOURCES talker.cpp)
lineup_add_component(listener SOURCES listener.cpp)
