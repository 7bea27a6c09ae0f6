surfscout_add_plugin(surfscout_gtsp_two_opt SOURCES gtsp_two_opt.cpp)

if(SURFSCOUT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
