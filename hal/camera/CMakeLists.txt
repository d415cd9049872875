# Real cameras through OpenCV (docs/hal/cameras.md).
# lineup_hal_camera_core: stereo pairing, the calibration file and rectification, V4L2 capture
# threads, image-sequence replay; no DDS. OpenCV stays inside its .cpp files.
# lineup_hal_camera: the `v4l2` and `replay` Camera and StereoCamera backends, registered when
# the library is loaded.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)

add_library(lineup_hal_camera_core STATIC src/pairing.cpp src/calibration_file.cpp src/capture.cpp src/replay.cpp
                                          src/stereo_calibration.cpp)
add_library(lineup::hal_camera_core ALIAS lineup_hal_camera_core)
set_target_properties(lineup_hal_camera_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(lineup_hal_camera_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(lineup_hal_camera_core PUBLIC lineup::hal Threads::Threads
                      PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d)
lineup_set_warnings(lineup_hal_camera_core)

add_library(lineup_hal_camera SHARED src/backend.cpp)
add_library(lineup::hal_camera ALIAS lineup_hal_camera)
set_target_properties(lineup_hal_camera PROPERTIES EXPORT_NAME hal_camera OUTPUT_NAME lineup_hal_camera INSTALL_RPATH "$ORIGIN")
target_link_libraries(lineup_hal_camera PUBLIC lineup::hal PRIVATE lineup_hal_camera_core spdlog::spdlog)
lineup_set_warnings(lineup_hal_camera)
install(TARGETS lineup_hal_camera LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Never unloaded: the registry (in lineup_hal) keeps this library's factories.
target_link_options(lineup_hal_camera PRIVATE LINKER:-z,nodelete)
