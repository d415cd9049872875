# RWI base controller (docs/hal/rwi_base.md).
# lineup_hal_rwi_core: the protocol and the device (I/O thread); no DDS.
# lineup_hal_rwi: the `rwi` MobileBase and Bumpers backends and the `none` sonar and stripe backends, registered when the library is loaded.
add_library(lineup_hal_rwi_core STATIC src/protocol.cpp src/device.cpp src/config.cpp)
add_library(lineup::hal_rwi_core ALIAS lineup_hal_rwi_core)
set_target_properties(lineup_hal_rwi_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(lineup_hal_rwi_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(lineup_hal_rwi_core PUBLIC lineup::hal_serial lineup::core Threads::Threads)
lineup_set_warnings(lineup_hal_rwi_core)

add_library(lineup_hal_rwi SHARED src/backend.cpp)
add_library(lineup::hal_rwi ALIAS lineup_hal_rwi)
set_target_properties(lineup_hal_rwi PROPERTIES EXPORT_NAME hal_rwi OUTPUT_NAME lineup_hal_rwi INSTALL_RPATH "$ORIGIN")
target_link_libraries(lineup_hal_rwi PUBLIC lineup::hal lineup_hal_rwi_core PRIVATE spdlog::spdlog)
lineup_set_warnings(lineup_hal_rwi)
install(TARGETS lineup_hal_rwi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# The emulator (tests and lineup_rwi_emulator).
add_library(lineup_hal_rwi_emulator STATIC src/emulator.cpp)
target_link_libraries(lineup_hal_rwi_emulator PUBLIC lineup_hal_rwi_core)
lineup_set_warnings(lineup_hal_rwi_emulator)
add_executable(lineup_rwi_emulator tools/rwi_emulator.cpp)
target_link_libraries(lineup_rwi_emulator PRIVATE lineup_hal_rwi_emulator CLI11::CLI11)
lineup_set_warnings(lineup_rwi_emulator)
# Never unloaded: the registry (in lineup_hal, which stays loaded) keeps this library's factories,
# and a second load would register them twice.
target_link_options(lineup_hal_rwi PRIVATE LINKER:-z,nodelete)
