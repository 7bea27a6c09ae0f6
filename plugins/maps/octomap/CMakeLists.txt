find_package(octomap REQUIRED)

surfscout_add_plugin(surfscout_octomap
  SOURCES src/octomap_map.cpp
  LIBRARIES ${OCTOMAP_LIBRARIES}
  INCLUDE_DIRS ${OCTOMAP_INCLUDE_DIRS})

if(SURFSCOUT_BUILD_TESTS)
  surfscout_add_gtest(octomap_map_test SOURCES tests/octomap_map_test.cpp
                      LIBRARIES surfscout_host DEPENDS surfscout_octomap)
endif()
if(SURFSCOUT_BUILD_BENCHMARKS)
  surfscout_add_benchmark(octomap_benchmark SOURCES benchmarks/octomap_benchmark.cpp
    LIBRARIES surfscout_host benchmark::benchmark ${OCTOMAP_LIBRARIES} DEPENDS surfscout_octomap)
  target_include_directories(octomap_benchmark PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_compile_definitions(octomap_benchmark PRIVATE
    SURFSCOUT_OCTOMAP_PLUGIN="$<TARGET_FILE:surfscout_octomap>")
endif()
