# Not a test: a quality table (gaps to exact, reference and literature optima), run by hand.
add_executable(tour_benchmark tour_benchmark.cpp)
target_compile_options(tour_benchmark PRIVATE ${SURFSCOUT_WARNINGS})
target_link_libraries(tour_benchmark PRIVATE surfscout_core)
target_compile_definitions(tour_benchmark PRIVATE
  SURFSCOUT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
# The solvers are loaded through the plugin host from the build's plugin folder.
add_dependencies(tour_benchmark surfscout_two_opt surfscout_gtsp_two_opt)
