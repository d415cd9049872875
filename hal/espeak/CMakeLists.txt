# Speech with espeak-ng (docs/hal/speech_espeak.md).
# lineup_hal_espeak_core: the synthesizer (one worker thread owns libespeak-ng) and WAV files; no DDS.
# lineup_hal_espeak: the `espeak` Speech backend, registered when the library is loaded.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)

add_library(lineup_hal_espeak_core STATIC src/synthesizer.cpp src/wav.cpp)
add_library(lineup::hal_espeak_core ALIAS lineup_hal_espeak_core)
set_target_properties(lineup_hal_espeak_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(lineup_hal_espeak_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(lineup_hal_espeak_core PUBLIC lineup::hal Threads::Threads PRIVATE PkgConfig::ESPEAK_NG)
lineup_set_warnings(lineup_hal_espeak_core)

add_library(lineup_hal_espeak SHARED src/backend.cpp)
add_library(lineup::hal_espeak ALIAS lineup_hal_espeak)
set_target_properties(lineup_hal_espeak PROPERTIES EXPORT_NAME hal_espeak OUTPUT_NAME lineup_hal_espeak INSTALL_RPATH "$ORIGIN")
target_link_libraries(lineup_hal_espeak PUBLIC lineup::hal PRIVATE lineup_hal_espeak_core spdlog::spdlog)
lineup_set_warnings(lineup_hal_espeak)
install(TARGETS lineup_hal_espeak LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Never unloaded: the registry (in lineup_hal) keeps this library's factory.
target_link_options(lineup_hal_espeak PRIVATE LINKER:-z,nodelete)
