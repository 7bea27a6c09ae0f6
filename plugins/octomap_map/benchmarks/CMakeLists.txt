# Not a test: timing belongs in benchmarks, run by hand.
add_executable(octomap_benchmark octomap_benchmark.cpp)
target_compile_options(octomap_benchmark PRIVATE ${SURFSCOUT_WARNINGS})
target_include_directories(octomap_benchmark PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(octomap_benchmark PRIVATE surfscout_core benchmark::benchmark
                                                ${OCTOMAP_LIBRARIES})
target_compile_definitions(octomap_benchmark PRIVATE
  SURFSCOUT_OCTOMAP_PLUGIN="$<TARGET_FILE:surfscout_octomap_map>")
add_dependencies(octomap_benchmark surfscout_octomap_map)
