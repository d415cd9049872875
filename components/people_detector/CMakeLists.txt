# People detection (issue 4): the plain library first; the DDS component comes later.
add_subdirectory(lib)
