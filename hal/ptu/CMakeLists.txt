# Directed Perception pan-tilt unit (docs/hal/ptu.md).
# lineup_hal_ptu_core: the protocol and the device (I/O thread); no DDS.
# lineup_hal_ptu: the `ptu` PanTilt backend, registered when the library is loaded.
add_library(lineup_hal_ptu_core STATIC src/protocol.cpp src/device.cpp src/config.cpp)
add_library(lineup::hal_ptu_core ALIAS lineup_hal_ptu_core)
set_target_properties(lineup_hal_ptu_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(lineup_hal_ptu_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(lineup_hal_ptu_core PUBLIC lineup::hal_serial lineup::core Threads::Threads)
lineup_set_warnings(lineup_hal_ptu_core)

add_library(lineup_hal_ptu SHARED src/backend.cpp)
add_library(lineup::hal_ptu ALIAS lineup_hal_ptu)
set_target_properties(lineup_hal_ptu PROPERTIES EXPORT_NAME hal_ptu OUTPUT_NAME lineup_hal_ptu INSTALL_RPATH "$ORIGIN")
target_link_libraries(lineup_hal_ptu PUBLIC lineup::hal lineup_hal_ptu_core PRIVATE spdlog::spdlog)
lineup_set_warnings(lineup_hal_ptu)
install(TARGETS lineup_hal_ptu LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# The emulator (tests and lineup_ptu_emulator).
add_library(lineup_hal_ptu_emulator STATIC src/emulator.cpp)
target_link_libraries(lineup_hal_ptu_emulator PUBLIC lineup_hal_ptu_core)
lineup_set_warnings(lineup_hal_ptu_emulator)
add_executable(lineup_ptu_emulator tools/ptu_emulator.cpp)
target_link_libraries(lineup_ptu_emulator PRIVATE lineup_hal_ptu_emulator CLI11::CLI11)
lineup_set_warnings(lineup_ptu_emulator)
# Never unloaded: the registry (in lineup_hal, which stays loaded) keeps this library's factories,
# and a second load would register them twice.
target_link_options(lineup_hal_ptu PRIVATE LINKER:-z,nodelete)
