# Not a test: timing belongs in benchmarks, run by hand. Only the benchmark
# links Open3D; the plugin itself links the core alone. It compiles the
# plugin's volume source directly to count voxel updates.
find_package(Open3D)
if(NOT Open3D_FOUND)
  message(STATUS "tsdf_benchmark: Open3D not found (Debian: libopen3d-dev), not built")
  return()
endif()
add_executable(tsdf_benchmark tsdf_benchmark.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../src/tsdf_volume.cpp)
target_compile_options(tsdf_benchmark PRIVATE ${SURFSCOUT_WARNINGS})
target_include_directories(tsdf_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_link_libraries(tsdf_benchmark PRIVATE surfscout_core benchmark::benchmark Open3D::Open3D)
