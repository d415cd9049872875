# lineup::people_robot_frame: the detector's output in the robot frame (the pan-tilt head's
# geometry) and track ids. Plain C++, no middleware; used by the component and its tests.
add_library(lineup_people_robot_frame STATIC src/head_mount.cpp src/tracker.cpp)
add_library(lineup::people_robot_frame ALIAS lineup_people_robot_frame)
target_include_directories(lineup_people_robot_frame PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(lineup_people_robot_frame PUBLIC lineup::people_detection)
target_compile_features(lineup_people_robot_frame PUBLIC cxx_std_20)
set_target_properties(lineup_people_robot_frame PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(COMMAND lineup_set_warnings)
  lineup_set_warnings(lineup_people_robot_frame)
endif()
