add_subdirectory(lineup_host)
add_subdirectory(lineup)
