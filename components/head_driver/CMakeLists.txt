lineup_add_component(head_driver SOURCES head_driver.cpp LIBRARIES lineup::hal lineup::hal_ptu)
# The backend libraries register their backends when loaded, without being referenced: keep them.
target_link_options(lineup_component_head_driver PRIVATE LINKER:--no-as-needed)
