surfscout_add_plugin(surfscout_surface_frontier
  SOURCES src/surface_frontier_analyzer.cpp src/surface_cells.cpp)

if(SURFSCOUT_BUILD_TESTS)
  surfscout_add_gtest(surface_frontier_test SOURCES tests/surface_frontier_test.cpp
                      LIBRARIES surfscout_host DEPENDS surfscout_surface_frontier)
endif()
if(SURFSCOUT_BUILD_BENCHMARKS)
  surfscout_add_benchmark(analyzer_comparison_benchmark
    SOURCES benchmarks/analyzer_comparison_benchmark.cpp
    LIBRARIES surfscout_host surfscout_sim
    DEPENDS surfscout_surface_frontier surfscout_poisson surfscout_depth_camera surfscout_tsdf)
endif()
