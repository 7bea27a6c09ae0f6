surfscout_add_plugin(surfscout_gtsp_two_opt
  SOURCES src/gtsp_frame.cpp src/gtsp_search.cpp src/gtsp_moves.cpp src/gtsp_two_opt.cpp)

if(SURFSCOUT_BUILD_TESTS)
  # Both local-search solvers (two_opt and gtsp_two_opt) against exact optima.
  surfscout_add_gtest(tour_solvers_test SOURCES tests/tour_solvers_test.cpp
                      LIBRARIES surfscout_host DEPENDS surfscout_two_opt surfscout_gtsp_two_opt)
endif()
if(SURFSCOUT_BUILD_BENCHMARKS)
  # A quality table of every tour solver (gaps to exact, reference and
  # literature optima), run by hand.
  surfscout_add_benchmark(tour_benchmark SOURCES benchmarks/tour_benchmark.cpp
    LIBRARIES surfscout_host
    DEPENDS surfscout_two_opt surfscout_gtsp_two_opt surfscout_nlopt_refined)
endif()
