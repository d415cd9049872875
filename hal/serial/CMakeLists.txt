# POSIX serial port (termios) and pseudo-terminals for device emulators; no DDS.
add_library(lineup_hal_serial STATIC src/serial_port.cpp)
add_library(lineup::hal_serial ALIAS lineup_hal_serial)
set_target_properties(lineup_hal_serial PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(lineup_hal_serial PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
lineup_set_warnings(lineup_hal_serial)
