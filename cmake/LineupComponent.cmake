# lineup_add_component(<name> SOURCES <files...> [LIBRARIES <targets...>])
#
# Builds a loadable component plugin `liblineup_<name>.so` from sources that register one
# component with LINEUP_REGISTER_COMPONENT, and installs it where lineup_host looks for
# components (<prefix>/lib/lineup/components). A deployment file names it as `library: <name>`.
# Works in the Lineup tree and, through find_package(lineup), in other projects.
function(lineup_add_component name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "lineup_add_component(${name}): SOURCES is required")
  endif()
  set(target lineup_component_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME lineup_${name} PREFIX lib
                                             CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                             INSTALL_RPATH "$ORIGIN/../..")
  target_compile_features(${target} PRIVATE cxx_std_20)
  target_link_libraries(${target} PRIVATE lineup::core ${ARG_LIBRARIES})
  if(DEFINED LINEUP_BUILD_COMPONENT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${LINEUP_BUILD_COMPONENT_DIR}")
  endif()
  if(COMMAND lineup_set_warnings)
    lineup_set_warnings(${target})
  endif()
  if(NOT DEFINED LINEUP_COMPONENT_DIR)
    set(LINEUP_COMPONENT_DIR "lib/lineup/components")
  endif()
  install(TARGETS ${target} LIBRARY DESTINATION "${LINEUP_COMPONENT_DIR}")
endfunction()
