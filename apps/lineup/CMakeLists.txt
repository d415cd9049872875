add_executable(lineup main.cpp json_text.cpp)
target_link_libraries(lineup PRIVATE lineup::core CLI11::CLI11)
lineup_set_warnings(lineup)
set_target_properties(lineup PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS lineup EXPORT lineupTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `lineup detect` (detect_command.cpp): the people detector on image files. It brings OpenCV
# (imgcodecs, imgproc) and the detector library into this tool; the other subcommands do not
# use them.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
target_sources(lineup PRIVATE detect_command.cpp)
target_link_libraries(lineup PRIVATE lineup::people_detector_params opencv_core opencv_imgproc
                                     opencv_imgcodecs yaml-cpp)
# The errand's commands (order, errand status/cancel): apps/lineup/errand_commands.cpp.
target_sources(lineup PRIVATE errand_commands.cpp)
target_link_libraries(lineup PRIVATE lineup::errand)
target_compile_definitions(lineup PRIVATE LINEUP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
# `lineup calibrate` (calibrate_command.cpp): stereo calibration, in lineup_hal_camera_core.
target_sources(lineup PRIVATE calibrate_command.cpp)
target_link_libraries(lineup PRIVATE lineup::hal_camera_core)
