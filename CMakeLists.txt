cmake_minimum_required(VERSION 3.25)
project(lineup VERSION 0.1.0 DESCRIPTION "Lineup: a robot that stands in line, on a DDS component framework"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Plugins and the SDK export only what they mean to export.
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(LINEUP_BUILD_TESTS "Build the tests and benchmarks" ON)
option(LINEUP_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(LineupWarnings)

if(LINEUP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Where installed components and config live, relative to the install prefix.
set(LINEUP_COMPONENT_DIR "${CMAKE_INSTALL_LIBDIR}/lineup/components")
set(LINEUP_DATA_DIR "${CMAKE_INSTALL_DATADIR}/lineup")
# Build-tree locations, so that everything runs from the build directory as well.
set(LINEUP_BUILD_COMPONENT_DIR "${PROJECT_BINARY_DIR}/components/lib")
file(MAKE_DIRECTORY "${LINEUP_BUILD_COMPONENT_DIR}")

include(LineupComponent)

add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(hal)
add_subdirectory(apps)

install(DIRECTORY config/ DESTINATION "${LINEUP_DATA_DIR}/config")

include(LineupPackage)

if(LINEUP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
