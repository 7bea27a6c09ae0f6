surfscout_add_plugin(surfscout_fcl
  SOURCES src/fcl_collision_checker.cpp src/plugin.cpp
  LIBRARIES fcl)

if(SURFSCOUT_BUILD_TESTS)
  surfscout_add_gtest(fcl_collision_test SOURCES tests/fcl_collision_test.cpp
                      LIBRARIES surfscout_host surfscout_testing DEPENDS surfscout_fcl)
  target_compile_definitions(fcl_collision_test PRIVATE
    SURFSCOUT_FCL_COLLISION_PLUGIN="$<TARGET_FILE:surfscout_fcl>")
endif()
if(SURFSCOUT_BUILD_BENCHMARKS)
  surfscout_add_benchmark(collision_benchmark SOURCES benchmarks/collision_benchmark.cpp
    LIBRARIES surfscout_sim surfscout_testing benchmark::benchmark DEPENDS surfscout_fcl)
  target_compile_definitions(collision_benchmark PRIVATE
    SURFSCOUT_FCL_COLLISION_PLUGIN="$<TARGET_FILE:surfscout_fcl>")
endif()
