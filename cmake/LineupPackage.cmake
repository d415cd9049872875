# Installs the SDK as a CMake package: find_package(lineup) gives lineup::msgs, lineup::core and
# lineup_add_component().
include(CMakePackageConfigHelpers)
set(LINEUP_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/lineup")
install(EXPORT lineupTargets NAMESPACE lineup:: FILE lineupTargets.cmake DESTINATION "${LINEUP_CMAKE_DIR}")
configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/lineupConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/lineupConfig.cmake" INSTALL_DESTINATION "${LINEUP_CMAKE_DIR}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/lineupConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/lineupConfig.cmake" "${PROJECT_BINARY_DIR}/lineupConfigVersion.cmake"
              "${CMAKE_CURRENT_LIST_DIR}/LineupComponent.cmake"
        DESTINATION "${LINEUP_CMAKE_DIR}")
