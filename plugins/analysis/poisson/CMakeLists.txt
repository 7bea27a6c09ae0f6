# Debian's Open3D package takes no version argument.
find_package(Open3D REQUIRED)

surfscout_add_plugin(surfscout_poisson
  SOURCES src/poisson_analyzer.cpp
  LIBRARIES Open3D::Open3D)

if(SURFSCOUT_BUILD_TESTS)
  surfscout_add_gtest(poisson_analyzer_test SOURCES tests/poisson_analyzer_test.cpp
                      LIBRARIES surfscout_host DEPENDS surfscout_poisson)
endif()
if(SURFSCOUT_BUILD_BENCHMARKS)
  surfscout_add_benchmark(analysis_benchmark SOURCES benchmarks/analysis_benchmark.cpp
    LIBRARIES surfscout_sim benchmark::benchmark DEPENDS surfscout_poisson)
  target_compile_definitions(analysis_benchmark PRIVATE
    SURFSCOUT_POISSON_ANALYZER_LIBRARY="$<TARGET_FILE:surfscout_poisson>")
endif()
