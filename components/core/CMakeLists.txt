# The component SDK: the only code that includes Fast DDS headers.
configure_file(version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/include/lineup/core/version.hpp" @ONLY)

add_library(lineup_core SHARED
  src/clock.cpp
  src/context.cpp
  src/dds_endpoints.cpp
  src/dds_participant.cpp
  src/executor.cpp
  src/host.cpp
  src/host_config.cpp
  src/parameters.cpp
)
add_library(lineup::core ALIAS lineup_core)
set_target_properties(lineup_core PROPERTIES EXPORT_NAME core OUTPUT_NAME lineup_core
                                             VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                             INSTALL_RPATH "$ORIGIN")
target_include_directories(lineup_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lineup_core
  PUBLIC lineup::msgs spdlog::spdlog Threads::Threads
  PRIVATE fastrtps fastcdr yaml-cpp ${CMAKE_DL_LIBS})
target_compile_definitions(lineup_core PRIVATE
  LINEUP_SOURCE_PROFILES_FILE="${PROJECT_SOURCE_DIR}/config/dds/lineup.xml"
  LINEUP_BUILD_COMPONENT_DIR="${LINEUP_BUILD_COMPONENT_DIR}")
lineup_set_warnings(lineup_core)

install(TARGETS lineup_core EXPORT lineupTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/lineup DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/include/lineup/core/version.hpp"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lineup/core)
