surfscout_add_plugin(surfscout_tsdf
  SOURCES src/tsdf_volume.cpp src/tsdf_surface_model.cpp)

if(SURFSCOUT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
