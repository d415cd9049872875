# Localisation (issue 5, part A): the plain MCL library (the component comes next).
add_subdirectory(lib)
