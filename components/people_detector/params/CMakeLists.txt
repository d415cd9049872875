# lineup::people_detector_params: the detector's parameters on lineup::Parameters, shared by the
# people_detector component and `lineup detect --params`.
add_library(lineup_people_detector_params STATIC src/detector_params.cpp)
add_library(lineup::people_detector_params ALIAS lineup_people_detector_params)
target_include_directories(lineup_people_detector_params PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(lineup_people_detector_params PUBLIC lineup::people_robot_frame lineup::core)
set_target_properties(lineup_people_detector_params PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(COMMAND lineup_set_warnings)
  lineup_set_warnings(lineup_people_detector_params)
endif()
