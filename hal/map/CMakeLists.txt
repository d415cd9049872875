# lineup_map: the floor plan shared by the simulator and navigation (one file format for both):
# planar geometry (lineup/geom), the occupancy grid in the ROS map_server convention (YAML + PGM)
# with its sidecar of named places (lineup/map), and the strict YAML reader of the project's data
# files. A plain library: no DDS, no OpenCV.
add_library(lineup_map STATIC
  src/geometry.cpp
  src/occupancy_map.cpp
)
add_library(lineup::map ALIAS lineup_map)
target_include_directories(lineup_map PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(lineup_map PUBLIC yaml-cpp)
lineup_set_warnings(lineup_map)
