# lineup::people_detection: stereo people detection (paper, Section 3.1), no middleware.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)

add_library(lineup_people_detection
  src/detector.cpp
  src/blur.cpp
  src/disparity.cpp)
add_library(lineup::people_detection ALIAS lineup_people_detection)
target_include_directories(lineup_people_detection PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(lineup_people_detection PUBLIC cxx_std_20)
# OpenCV stays private: only src/disparity.cpp and src/blur.cpp include it.
target_link_libraries(lineup_people_detection PRIVATE opencv_core opencv_imgproc opencv_calib3d)
set_target_properties(lineup_people_detection PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(COMMAND lineup_set_warnings)
  lineup_set_warnings(lineup_people_detection)
endif()
# The per-pixel and per-cell loops of stages 2-7 gain from -O3's vectoriser (measured in
# test/bench/detection_speed); the rest of the project stays at the build type's level.
target_compile_options(lineup_people_detection PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O3>)
