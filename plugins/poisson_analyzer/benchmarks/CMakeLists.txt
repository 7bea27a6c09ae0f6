# Not a test: timing belongs in benchmarks, run by hand. Loads the plugin
# through the plugin host, as the run loop does.
add_executable(analysis_benchmark analysis_benchmark.cpp)
target_compile_options(analysis_benchmark PRIVATE ${SURFSCOUT_WARNINGS})
target_link_libraries(analysis_benchmark PRIVATE surfscout_core benchmark::benchmark)
add_dependencies(analysis_benchmark surfscout_poisson_analyzer)
target_compile_definitions(analysis_benchmark PRIVATE
  SURFSCOUT_POISSON_ANALYZER_LIBRARY="$<TARGET_FILE:surfscout_poisson_analyzer>"
  SURFSCOUT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
