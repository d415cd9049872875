# Hardware abstraction layer: device interfaces and their backends (simulator, real devices).
# Arrives with the HAL and simulator work (issue 3); nothing is built here yet.
add_subdirectory(sim)
