surfscout_add_plugin(surfscout_fcl_collision
  SOURCES src/fcl_collision_checker.cpp src/plugin.cpp
  LIBRARIES fcl)

if(SURFSCOUT_BUILD_BENCHMARKS)
  add_executable(collision_benchmark benchmarks/collision_benchmark.cpp
                 ${PROJECT_SOURCE_DIR}/core/conformance/src/grid_map_double.cpp)
  target_compile_options(collision_benchmark PRIVATE ${SURFSCOUT_WARNINGS})
  target_include_directories(collision_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/core/conformance/src)
  target_link_libraries(collision_benchmark PRIVATE surfscout_core benchmark::benchmark)
  target_compile_definitions(collision_benchmark PRIVATE
    SURFSCOUT_FCL_COLLISION_PLUGIN="$<TARGET_FILE:surfscout_fcl_collision>")
  add_dependencies(collision_benchmark surfscout_fcl_collision)
endif()

if(SURFSCOUT_BUILD_TESTS)
  add_executable(fcl_collision_test tests/fcl_collision_test.cpp
                 ${PROJECT_SOURCE_DIR}/core/conformance/src/grid_map_double.cpp)
  target_compile_options(fcl_collision_test PRIVATE ${SURFSCOUT_WARNINGS})
  target_include_directories(fcl_collision_test PRIVATE ${PROJECT_SOURCE_DIR}/core/conformance/src)
  target_link_libraries(fcl_collision_test PRIVATE surfscout_core GTest::gtest_main)
  target_compile_definitions(fcl_collision_test PRIVATE
    SURFSCOUT_FCL_COLLISION_PLUGIN="$<TARGET_FILE:surfscout_fcl_collision>")
  add_dependencies(fcl_collision_test surfscout_fcl_collision)
  include(GoogleTest)
  gtest_discover_tests(fcl_collision_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()
