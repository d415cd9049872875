add_subdirectory(core)
add_subdirectory(demo)
add_subdirectory(examples)
