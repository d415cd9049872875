lineup_add_component(base_driver SOURCES base_driver.cpp LIBRARIES lineup::hal lineup::hal_rwi)
# The backend libraries register their backends when loaded, without being referenced: keep them.
target_link_options(lineup_component_base_driver PRIVATE LINKER:--no-as-needed)
