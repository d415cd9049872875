# lineup::cup_detection: is there a cup in the holder? Image change against an empty-holder
# reference (paper, Section 4), no middleware. OpenCV stays private (src/ only).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(lineup_cup_detection STATIC src/change_detector.cpp)
add_library(lineup::cup_detection ALIAS lineup_cup_detection)
target_include_directories(lineup_cup_detection PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(lineup_cup_detection SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_features(lineup_cup_detection PUBLIC cxx_std_20)
target_link_libraries(lineup_cup_detection PRIVATE opencv_core opencv_imgproc)
set_target_properties(lineup_cup_detection PROPERTIES POSITION_INDEPENDENT_CODE ON)
lineup_set_warnings(lineup_cup_detection)
