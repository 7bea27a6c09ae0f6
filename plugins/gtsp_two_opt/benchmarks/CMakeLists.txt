# Not a test: a quality table (gaps to exact, reference and literature optima;
# inspection tours with and without refinement), run by hand.
add_executable(tour_benchmark tour_benchmark.cpp
               ${PROJECT_SOURCE_DIR}/core/conformance/src/grid_map_double.cpp)
target_compile_options(tour_benchmark PRIVATE ${SURFSCOUT_WARNINGS})
target_include_directories(tour_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/core/conformance/src)
target_link_libraries(tour_benchmark PRIVATE surfscout_core)
target_compile_definitions(tour_benchmark PRIVATE
  SURFSCOUT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
# The solvers and the checker are loaded through the plugin host from the
# build's plugin folder.
add_dependencies(tour_benchmark surfscout_two_opt surfscout_gtsp_two_opt surfscout_nlopt_refined
                 surfscout_fcl_collision)
