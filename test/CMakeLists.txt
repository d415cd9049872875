find_package(Catch2 REQUIRED)

# Catch2's main is compiled once.
add_library(lineup_catch_main STATIC unit/catch_main.cpp)
target_link_libraries(lineup_catch_main PUBLIC Catch2::Catch2)

# Every test process gets the project's loopback profile, a data-sharing directory of its own
# (removed by the SDK when the process ends) and its own DDS domain.
# Under LINEUP_SANITIZE, ASan's new/delete size check is off: libfastrtps 2.9.1 itself trips it
# (RTPSWriter/RTPSReader destructors delete statistics objects through the wrong type).
set(LINEUP_TEST_EXTRA_ENV "")
if(LINEUP_SANITIZE)
  set(LINEUP_TEST_EXTRA_ENV ";ASAN_OPTIONS=new_delete_type_mismatch=0")
endif()
function(lineup_test_env test domain)
  set_tests_properties(${test} PROPERTIES ENVIRONMENT
    "LINEUP_DDS_PROFILES=${PROJECT_SOURCE_DIR}/config/dds/lineup.xml;LINEUP_SHM_DIR=/dev/shm/lineup_test_${test};LINEUP_TEST_SHM_DIR=/dev/shm/lineup_test_${test};LINEUP_DOMAIN=${domain}${LINEUP_TEST_EXTRA_ENV}")
endfunction()

function(lineup_catch_test name domain)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lineup_catch_main lineup::core)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  lineup_set_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
  lineup_test_env(${name} ${domain})
endfunction()

# Fixture plugins for the host's error paths (not installed).
foreach(fixture throwing_component:fixture_throwing bad_abi_component:fixture_bad_abi no_entry:fixture_no_entry)
  string(REPLACE ":" ";" parts ${fixture})
  list(GET parts 0 src)
  list(GET parts 1 lib)
  add_library(${lib} MODULE plugins/${src}.cpp)
  target_link_libraries(${lib} PRIVATE lineup::core)
  set_target_properties(${lib} PROPERTIES OUTPUT_NAME lineup_${lib} LIBRARY_OUTPUT_DIRECTORY "${LINEUP_BUILD_COMPONENT_DIR}")
endforeach()
add_custom_target(lineup_test_fixtures DEPENDS fixture_throwing fixture_bad_abi fixture_no_entry
                                               lineup_component_talker lineup_component_listener
                                               lineup_component_echo)

lineup_catch_test(lineup_unit_tests 0
  unit/parameters_test.cpp unit/executor_test.cpp unit/host_config_test.cpp unit/msgs_test.cpp)
target_link_libraries(lineup_unit_tests PRIVATE fastrtps fastcdr)

lineup_catch_test(lineup_endpoints_tests 61 unit/endpoints_test.cpp)
lineup_catch_test(lineup_msgs_datasharing_tests 91 unit/msgs_datasharing_test.cpp)
target_link_libraries(lineup_msgs_datasharing_tests PRIVATE fastrtps fastcdr)
lineup_catch_test(lineup_host_tests 62 integration/host_test.cpp)
add_dependencies(lineup_host_tests lineup_test_fixtures)

# lineup_host refuses bad input with one clear message, a non-zero exit, and nothing left behind.
set(bad_cases
  "malformed|malformed YAML at line"
  "unknown_host_key|host.domian: unknown key"
  "unknown_key|component 't': unknown parameter 'speed'"
  "wrong_type|parameter 'rate_hz' must be a number"
  "missing_library|library 'no_such_component' not found"
  "no_entry|has no lineup_component_entry entry point"
  "abi_mismatch|built for component ABI 999"
  "duplicate_name|instance name 't' is used twice"
  "unknown_profile|unknown DDS participant profile 'no_such_profile'"
  "throws_in_configure|component 'cam' \\(fixture::Throwing\\) failed to configure: camera /dev/video9 not found")
set(domain 70)
foreach(case IN LISTS bad_cases)
  string(FIND "${case}" "|" bar)
  string(SUBSTRING "${case}" 0 ${bar} name)
  math(EXPR start "${bar} + 1")
  string(SUBSTRING "${case}" ${start} -1 regex)
  add_test(NAME host_rejects_${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/expect_failure.sh "${regex}"
                   $<TARGET_FILE:lineup_host> --config ${CMAKE_CURRENT_SOURCE_DIR}/integration/bad/${name}.yaml
                   --domain ${domain})
  lineup_test_env(host_rejects_${name} ${domain})
  math(EXPR domain "${domain} + 1")
endforeach()

# Two host processes on one machine, and the command-line tool against them.
add_test(NAME two_hosts COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/two_hosts.sh
                                $<TARGET_FILE:lineup_host> $<TARGET_FILE:lineup> ${CMAKE_CURRENT_SOURCE_DIR}/integration)
lineup_test_env(two_hosts 63)
set_tests_properties(two_hosts PROPERTIES RUN_SERIAL TRUE TIMEOUT 120)

# The robot's two-computer split over UDP, with two network namespaces (needs root; else skipped).
add_test(NAME netns_split COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/netns_split.sh
                                  $<TARGET_FILE:lineup_host> ${PROJECT_SOURCE_DIR})
lineup_test_env(netns_split 67)
set_tests_properties(netns_split PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60 RUN_SERIAL TRUE)

# The SDK installed as a package: an out-of-tree component built against it, loaded into the
# installed host.
add_test(NAME sdk_install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${PROJECT_BINARY_DIR}
                                  ${CMAKE_CURRENT_SOURCE_DIR}/install ${CMAKE_CURRENT_BINARY_DIR}/install_test)
lineup_test_env(sdk_install 64)
set_tests_properties(sdk_install PROPERTIES TIMEOUT 600)

# docs/writing-a-component.md quotes components/examples/echo.cpp whole: keep them equal.
add_test(NAME docs_example_in_sync
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/doc_quotes_file.sh
                 ${PROJECT_SOURCE_DIR}/docs/writing-a-component.md ${PROJECT_SOURCE_DIR}/components/examples/echo.cpp)

add_subdirectory(bench)
add_subdirectory(sim)
add_subdirectory(sim_render)
add_subdirectory(hal)
add_subdirectory(camera)
add_subdirectory(people_detection)
add_subdirectory(people_detector)
add_subdirectory(hal_devices)
add_subdirectory(errand)
add_subdirectory(line)
add_subdirectory(navigation)
add_subdirectory(localization)
add_subdirectory(lockstep)
add_subdirectory(hal_speech)
add_subdirectory(hal_camera)
