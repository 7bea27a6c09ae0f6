# The volume (src/tsdf_volume.hpp and the sources below) is apart from its
# plugin adapter, so that the benchmark can count its voxel updates directly.
set(TSDF_VOLUME_SOURCES src/tsdf_volume.cpp src/tsdf_integration.cpp src/tsdf_extraction.cpp
    src/tsdf_mesh.cpp)
surfscout_add_plugin(surfscout_tsdf
  SOURCES ${TSDF_VOLUME_SOURCES} src/tsdf_surface_model.cpp)
# GCC vectorises the voxel loops only when a square root need not set errno
# and, for the update's comparisons and selects, without -ftrapping-math.
# Nothing reads errno and no floating-point trap is ever enabled, so the
# results are the same to the bit.
set_source_files_properties(src/tsdf_integration.cpp PROPERTIES
                            COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")

if(SURFSCOUT_BUILD_TESTS)
  surfscout_add_gtest(tsdf_test SOURCES tests/tsdf_test.cpp
                      LIBRARIES surfscout_host DEPENDS surfscout_tsdf)
endif()
# Only the benchmark links Open3D (its reference TSDF); the plugin links the sdk alone.
find_package(Open3D)
if(SURFSCOUT_BUILD_BENCHMARKS AND Open3D_FOUND)
  surfscout_add_benchmark(tsdf_benchmark SOURCES benchmarks/tsdf_benchmark.cpp ${TSDF_VOLUME_SOURCES}
    LIBRARIES surfscout_sdk benchmark::benchmark Open3D::Open3D)
  target_include_directories(tsdf_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
elseif(SURFSCOUT_BUILD_BENCHMARKS)
  message(STATUS "tsdf_benchmark: Open3D not found (Debian: libopen3d-dev), not built")
endif()
