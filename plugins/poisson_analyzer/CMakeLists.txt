# Debian's Open3D package takes no version argument.
find_package(Open3D REQUIRED)

surfscout_add_plugin(surfscout_poisson_analyzer
  SOURCES poisson_analyzer.cpp
  LIBRARIES Open3D::Open3D)

if(SURFSCOUT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
