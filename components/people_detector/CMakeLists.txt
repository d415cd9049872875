# People detection (issue 4): the plain library first; the DDS component comes later.
add_subdirectory(lib)
# The robot-frame/tracking helpers, the parameter binding and the DDS component
# (docs/components/people_detector.md).
add_subdirectory(robot)
add_subdirectory(params)
add_library(lineup_people_frame_input STATIC frame_input.cpp)
target_include_directories(lineup_people_frame_input PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lineup_people_frame_input PUBLIC lineup::people_detection lineup::msgs)
set_target_properties(lineup_people_frame_input PROPERTIES POSITION_INDEPENDENT_CODE ON)
lineup_set_warnings(lineup_people_frame_input)
lineup_add_component(people_detector SOURCES people_detector.cpp
                     LIBRARIES lineup::people_detector_params lineup_people_frame_input)
