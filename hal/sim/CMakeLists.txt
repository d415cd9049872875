# lineup_sim: the simulator's world as a plain C++ library (no DDS): people and lines, over lineup_map's map and places,
# the synchro-drive robot, range sensors, scenarios and traces. OpenCV is used only by the trace
# PNG writer (src/trace_png.cpp), privately.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(lineup_sim STATIC
  src/body.cpp
  src/demo_driver.cpp
  src/line_path.cpp
  src/map_generator.cpp
  src/personal_space.cpp
  src/robot.cpp
  src/scenario.cpp
  src/sensors.cpp
  src/trace.cpp
  src/trace_png.cpp
  src/world.cpp
)
add_library(lineup::sim ALIAS lineup_sim)
target_include_directories(lineup_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(lineup_sim SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(lineup_sim PUBLIC lineup::map PRIVATE yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs)
lineup_set_warnings(lineup_sim)

# Writes the standard floor plan (config/maps/xavier_floor.*): lineup_make_map <dir>
add_executable(lineup_make_map tools/make_map.cpp)
target_link_libraries(lineup_make_map PRIVATE lineup_sim)
lineup_set_warnings(lineup_make_map)

# Runs a scenario headless with a ground-truth demo driver; writes the trace CSV and PNG.
add_executable(lineup_sim_run tools/sim_run.cpp)
target_link_libraries(lineup_sim_run PRIVATE lineup_sim)
lineup_set_warnings(lineup_sim_run)
add_subdirectory(render)
