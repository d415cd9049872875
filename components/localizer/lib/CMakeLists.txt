# lineup::localization: Monte Carlo localisation on the occupancy map (issue 5), no middleware.
# OpenCV stays private: only src/likelihood_field.cpp includes it (cv::distanceTransform).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(lineup_localization STATIC
  src/likelihood_field.cpp
  src/mcl.cpp)
add_library(lineup::localization ALIAS lineup_localization)
target_include_directories(lineup_localization PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(lineup_localization SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_features(lineup_localization PUBLIC cxx_std_20)
target_link_libraries(lineup_localization PUBLIC lineup::map PRIVATE opencv_core opencv_imgproc)
set_target_properties(lineup_localization PROPERTIES POSITION_INDEPENDENT_CODE ON)
lineup_set_warnings(lineup_localization)
