find_package(embree 3 REQUIRED)
find_package(Threads REQUIRED)

surfscout_add_plugin(surfscout_depth_camera
  SOURCES depth_camera.cpp
  LIBRARIES embree Threads::Threads)

if(SURFSCOUT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
