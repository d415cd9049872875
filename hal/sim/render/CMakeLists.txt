# lineup_sim_render: ray-cast stereo and cup-holder camera images of the simulated world.
# Plain C++ (no DDS). OpenCV is used privately, only to write PNG files (image_io.hpp).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

add_library(lineup_sim_render STATIC
  src/body_model.cpp
  src/camera.cpp
  src/cup_holder.cpp
  src/image_io.cpp
  src/mip_texture.cpp
  src/noise.cpp
  src/scene.cpp
  src/stereo_renderer.cpp
)
add_library(lineup::sim_render ALIAS lineup_sim_render)
set_target_properties(lineup_sim_render PROPERTIES EXPORT_NAME sim_render
                                                   OUTPUT_NAME lineup_sim_render)
target_compile_features(lineup_sim_render PUBLIC cxx_std_20)
# The shared simulator vocabulary (lineup/sim/types.hpp) is header-only: use it directly rather
# than linking the world library; its planar types come from lineup_map.
target_include_directories(lineup_sim_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/../include>)
target_include_directories(lineup_sim_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(Threads REQUIRED)
target_link_libraries(lineup_sim_render PUBLIC Threads::Threads lineup::map
                                        PRIVATE opencv_core opencv_imgcodecs)
# The renderer's per-pixel passes gain a few per cent from -O3 (lineup_bench_sim_render); the
# images stay bit-identical (no fast-math: the golden-image test in test/sim_render checks).
target_compile_options(lineup_sim_render PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O3>)
if(COMMAND lineup_set_warnings)
  lineup_set_warnings(lineup_sim_render)
endif()
