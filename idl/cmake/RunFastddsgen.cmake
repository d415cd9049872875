# cmake -DFASTDDSGEN=<exe> -DOUT_DIR=<dir> -DINCLUDE_DIR=<dir> "-DIDL_FILES=a.idl;b.idl" -P RunFastddsgen.cmake
#
# Runs fastddsgen once for all IDL files. fastddsgen 2.3 prints its progress and its errors on
# stdout and may exit non-zero with a Java stack trace: keep the build log quiet on success and
# show everything on failure.
foreach(_v FASTDDSGEN OUT_DIR INCLUDE_DIR IDL_FILES)
  if(NOT DEFINED ${_v})
    message(FATAL_ERROR "RunFastddsgen.cmake: ${_v} is not set")
  endif()
endforeach()
file(MAKE_DIRECTORY "${OUT_DIR}")
execute_process(
  COMMAND "${FASTDDSGEN}" -replace -d "${OUT_DIR}" -I "${INCLUDE_DIR}" ${IDL_FILES}
  RESULT_VARIABLE _rc
  OUTPUT_VARIABLE _out
  ERROR_VARIABLE _err)
# Errors are reported on stdout as "file:line:col: error: ..." even when the exit code is 0.
if(NOT _rc EQUAL 0 OR _out MATCHES "error: " OR _out MATCHES "ERROR: ")
  message(FATAL_ERROR "fastddsgen failed (exit code ${_rc}):\n${_out}\n${_err}")
endif()
