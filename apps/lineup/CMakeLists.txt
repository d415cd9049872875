add_executable(lineup main.cpp json_text.cpp)
target_link_libraries(lineup PRIVATE lineup::core CLI11::CLI11)
lineup_set_warnings(lineup)
set_target_properties(lineup PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS lineup EXPORT lineupTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The errand's commands (order, errand status/cancel): apps/lineup/errand_commands.cpp.
target_sources(lineup PRIVATE errand_commands.cpp)
target_link_libraries(lineup PRIVATE lineup::errand)
target_compile_definitions(lineup PRIVATE LINEUP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
