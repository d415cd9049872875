# The navigator (issue 5): the plain library first, then the component adapter.
add_subdirectory(lib)
