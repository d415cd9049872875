# Shared by the detection benchmarks: body shapes, truth, statistics (bench_people) and PCL's
# people module on the same point cloud (pcl_people.cpp, the only file that includes PCL).
# VTK 9.1 on Debian 12 (pulled in by PCL's people headers) names MPI::MPI_C in its targets
# without finding MPI itself, and FindMPI's C part needs the C language.
enable_language(C)
find_package(MPI QUIET COMPONENTS C)
find_package(PCL 1.13 REQUIRED COMPONENTS common filters search segmentation people)
add_library(lineup_bench_detection_common STATIC bench_people.cpp pcl_people.cpp)
target_include_directories(lineup_bench_detection_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lineup_bench_detection_common PUBLIC lineup::people_detection
                                                           lineup::people_detector_params
                                                           lineup::sim_render)
target_include_directories(lineup_bench_detection_common SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(lineup_bench_detection_common PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(lineup_bench_detection_common PRIVATE ${PCL_LIBRARIES})
if(COMMAND lineup_set_warnings)
  lineup_set_warnings(lineup_bench_detection_common)
endif()
