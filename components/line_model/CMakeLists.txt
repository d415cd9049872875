# lineup::line_model: the line of people as a chain of personal spaces (paper, Section 2), with
# config/personal_space.yaml. A plain library (yaml-cpp only, privately).
add_library(lineup_line_model STATIC
  src/line_model.cpp
  src/personal_space.cpp)
add_library(lineup::line_model ALIAS lineup_line_model)
target_include_directories(lineup_line_model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(lineup_line_model PUBLIC cxx_std_20)
target_link_libraries(lineup_line_model PRIVATE yaml-cpp)
lineup_set_warnings(lineup_line_model)
