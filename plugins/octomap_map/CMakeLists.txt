find_package(octomap REQUIRED)

surfscout_add_plugin(surfscout_octomap_map
  SOURCES octomap_map.cpp
  LIBRARIES ${OCTOMAP_LIBRARIES}
  INCLUDE_DIRS ${OCTOMAP_INCLUDE_DIRS})

if(SURFSCOUT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
