find_package(embree 3 REQUIRED)
find_package(Threads REQUIRED)

surfscout_add_plugin(surfscout_depth_camera
  SOURCES src/depth_camera.cpp
  LIBRARIES embree Threads::Threads)

if(SURFSCOUT_BUILD_TESTS)
  surfscout_add_gtest(depth_camera_test SOURCES tests/depth_camera_test.cpp
                      LIBRARIES surfscout_sim DEPENDS surfscout_depth_camera)
endif()
if(SURFSCOUT_BUILD_BENCHMARKS)
  surfscout_add_benchmark(depth_camera_benchmark SOURCES benchmarks/depth_camera_benchmark.cpp
    LIBRARIES surfscout_sim embree Threads::Threads benchmark::benchmark
    DEPENDS surfscout_depth_camera)
  target_compile_definitions(depth_camera_benchmark PRIVATE
    SURFSCOUT_DEPTH_CAMERA_LIBRARY="$<TARGET_FILE:surfscout_depth_camera>")
endif()
