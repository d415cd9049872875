add_executable(lineup_host main.cpp)
target_link_libraries(lineup_host PRIVATE lineup::core CLI11::CLI11)
lineup_set_warnings(lineup_host)
# Installed binaries find lib/ beside bin/.
set_target_properties(lineup_host PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS lineup_host EXPORT lineupTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
