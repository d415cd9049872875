# The data contract: IDL files -> fastddsgen types + lineup_idlgen registry -> lineup_msgs.
#
# Consumers link lineup::msgs and include <lineup/msg/<domain>.hpp> (e.g. <lineup/msg/people.hpp>),
# which brings the fastddsgen type, the TypeInfo declarations and <lineup/msg/type_info.hpp>.
# For the PubSubType (TypeSupport) include <lineup/msg/<domain>PubSubTypes.h>.

find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

# The contract's IDL files, one per domain. Keep common.idl first.
set(LINEUP_IDL_DOMAINS
    common base range camera people line head speech cup errand nav sim system)

set(_idl_files "")
foreach(_d IN LISTS LINEUP_IDL_DOMAINS)
  list(APPEND _idl_files "${CMAKE_CURRENT_SOURCE_DIR}/${_d}.idl")
endforeach()

set(LINEUP_MSGS_GEN_ROOT "${CMAKE_CURRENT_BINARY_DIR}/gen")        # the include directory
set(_gen_dir "${LINEUP_MSGS_GEN_ROOT}/lineup/msg")                   # where the files land

# ---- host tool
add_executable(lineup_idlgen tools/idlgen.cpp)
lineup_set_warnings(lineup_idlgen)
# Read back the project's warning flags, to apply them to the generated registry only.
get_target_property(_lineup_warning_flags lineup_idlgen COMPILE_OPTIONS)

# ---- fastddsgen: all files in one invocation (each start costs ~1.5 s of JVM)
set(_fastddsgen_outputs "")
set(_fastddsgen_sources "")
set(_fastddsgen_headers "")
foreach(_d IN LISTS LINEUP_IDL_DOMAINS)
  list(APPEND _fastddsgen_sources "${_gen_dir}/${_d}.cxx" "${_gen_dir}/${_d}PubSubTypes.cxx")
  list(APPEND _fastddsgen_headers "${_gen_dir}/${_d}.h" "${_gen_dir}/${_d}PubSubTypes.h")
endforeach()
list(APPEND _fastddsgen_outputs ${_fastddsgen_sources} ${_fastddsgen_headers})

add_custom_command(
  OUTPUT ${_fastddsgen_outputs}
  COMMAND "${CMAKE_COMMAND}" "-DFASTDDSGEN=${FASTDDSGEN_EXECUTABLE}" "-DOUT_DIR=${_gen_dir}"
          "-DINCLUDE_DIR=${CMAKE_CURRENT_SOURCE_DIR}" "-DIDL_FILES=${_idl_files}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/RunFastddsgen.cmake"
  DEPENDS ${_idl_files} "${CMAKE_CURRENT_SOURCE_DIR}/cmake/RunFastddsgen.cmake"
  COMMENT "fastddsgen: generating the Fast DDS types of ${CMAKE_CURRENT_SOURCE_DIR}/*.idl"
  VERBATIM)

# ---- lineup_idlgen: per-domain .hpp, the registry, and the layout check
set(_idlgen_headers "")
foreach(_d IN LISTS LINEUP_IDL_DOMAINS)
  list(APPEND _idlgen_headers "${_gen_dir}/${_d}.hpp")
endforeach()
set(_registry "${_gen_dir}/registry.cpp")

add_custom_command(
  OUTPUT ${_idlgen_headers} "${_registry}"
  COMMAND lineup_idlgen -o "${_gen_dir}" -I "${CMAKE_CURRENT_SOURCE_DIR}" ${_idl_files}
  DEPENDS ${_idl_files} lineup_idlgen
  COMMENT "lineup_idlgen: generating the type registry and checking plain layouts"
  VERBATIM)

# ---- the library
add_library(lineup_msgs SHARED
  ${_fastddsgen_sources} ${_fastddsgen_headers} ${_idlgen_headers} "${_registry}"
  include/lineup/msg/type_info.hpp)
add_library(lineup::msgs ALIAS lineup_msgs)
set_target_properties(lineup_msgs PROPERTIES
  EXPORT_NAME msgs
  OUTPUT_NAME lineup_msgs
  # fastddsgen 2.3 defines eProsima_user_DllExport as nothing on non-Windows platforms (the
  # generated headers #define it unconditionally), so the generated classes carry no
  # visibility attribute: export everything of this library instead of the project-wide
  # hidden default. The library only contains the contract's types and their registry.
  CXX_VISIBILITY_PRESET default
  VISIBILITY_INLINES_HIDDEN OFF)
target_include_directories(lineup_msgs PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<BUILD_INTERFACE:${LINEUP_MSGS_GEN_ROOT}>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
# The generated headers include fastcdr and fastrtps/utils/fixed_size_string.hpp.
target_link_libraries(lineup_msgs PUBLIC fastcdr fastrtps)
target_compile_features(lineup_msgs PUBLIC cxx_std_20)
# Build time: every generated PubSubTypes.cxx pulls in the heavy Fast DDS headers (~15 s each on
# the 2-core build machine). Compile the generated sources as two unity translation units, one
# of the types and one of the type supports (the registry stays separate, see below).
set_target_properties(lineup_msgs PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
foreach(_d IN LISTS LINEUP_IDL_DOMAINS)
  set_source_files_properties("${_gen_dir}/${_d}.cxx" PROPERTIES UNITY_GROUP lineup_msgs_types)
  set_source_files_properties("${_gen_dir}/${_d}PubSubTypes.cxx" PROPERTIES UNITY_GROUP lineup_msgs_type_supports)
endforeach()
# Generated fastddsgen sources are not warning-clean: the project warnings go to the registry only.
if(_lineup_warning_flags)
  set_source_files_properties("${_registry}" PROPERTIES COMPILE_OPTIONS "${_lineup_warning_flags}")
endif()

# ---- install
install(TARGETS lineup_msgs EXPORT lineupTargets
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(FILES ${_fastddsgen_headers} ${_idlgen_headers} include/lineup/msg/type_info.hpp
  DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/lineup/msg")
install(FILES ${_idl_files} DESTINATION "${CMAKE_INSTALL_DATADIR}/lineup/idl")
