# Hardware abstraction layer: device interfaces and their backends (simulator, real devices).
# lineup_hal: the device interfaces (include/lineup/hal), the backend registry, the base
# driver's safety layer, and the built-in `sim` backends (DDS clients of the simulator
# component). Shared, so that every component plugin of a process sees one registry.
add_library(lineup_hal SHARED
  src/base_safety.cpp
  src/devices.cpp
  src/registry.cpp
  src/sim_base.cpp
  src/sim_camera.cpp
  src/sim_devices.cpp
)
add_library(lineup::hal ALIAS lineup_hal)
set_target_properties(lineup_hal PROPERTIES EXPORT_NAME hal OUTPUT_NAME lineup_hal INSTALL_RPATH "$ORIGIN")
target_include_directories(lineup_hal PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(lineup_hal PUBLIC lineup::core)
lineup_set_warnings(lineup_hal)
install(TARGETS lineup_hal LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

add_subdirectory(map)
add_subdirectory(sim)

# Real devices on serial lines, with their emulators (docs/hal/ptu.md, docs/hal/rwi_base.md).
add_subdirectory(serial)
add_subdirectory(ptu)
add_subdirectory(rwi)

# Speech with espeak-ng and cameras through OpenCV (docs/hal/speech_espeak.md, docs/hal/cameras.md).
add_subdirectory(espeak)
add_subdirectory(camera)
