add_executable(depth_camera_benchmark depth_camera_benchmark.cpp)
target_compile_options(depth_camera_benchmark PRIVATE ${SURFSCOUT_WARNINGS})
target_link_libraries(depth_camera_benchmark PRIVATE surfscout_core embree Threads::Threads
                                                     benchmark::benchmark)
# Loads the plugin through the plugin host, as the run loop does.
add_dependencies(depth_camera_benchmark surfscout_depth_camera)
target_compile_definitions(depth_camera_benchmark PRIVATE
  SURFSCOUT_DEPTH_CAMERA_LIBRARY="$<TARGET_FILE:surfscout_depth_camera>")
