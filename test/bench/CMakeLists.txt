# Transport benchmark: one-way latency through the SDK and through raw Fast DDS with the same
# QoS and profile. Run it by hand for numbers (see `lineup_bench_transport --help`); the ctest
# only checks that every stream delivers (--quick), never timing.
add_executable(lineup_bench_transport transport.cpp raw_dds.cpp)
# PRIVATE access to the SDK's internal QoS header (writer_qos/reader_qos), for "same QoS".
target_include_directories(lineup_bench_transport PRIVATE ${PROJECT_SOURCE_DIR}/components/core/src)
target_link_libraries(lineup_bench_transport PRIVATE lineup::core fastrtps fastcdr CLI11::CLI11)
lineup_set_warnings(lineup_bench_transport)

add_test(NAME bench_transport_smoke COMMAND lineup_bench_transport --quick)
lineup_test_env(bench_transport_smoke 65)
set_tests_properties(bench_transport_smoke PROPERTIES TIMEOUT 90)

add_subdirectory(sim_render)
add_subdirectory(sim)
add_subdirectory(errand_trials)
add_subdirectory(detection_common)
add_subdirectory(detection_speed)
add_subdirectory(detection_accuracy)
add_subdirectory(cup_detector)
add_subdirectory(line)
add_subdirectory(localization)
add_subdirectory(navigation)
