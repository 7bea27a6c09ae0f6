# Surface-based exploration (Song & Jo, ICRA 2018) and Online-INSP, the two
# planners of the paper, from one toolkit: sectors (IV.A), clustering, dual
# and primal sampling, tours with lazy path costs, frontier cover and
# shortening (IV.D). The toolkit is a static library that links the sdk alone,
# so the plugin, its tests and benchmarks share one build of it.
file(GLOB SBE_TOOLKIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM SBE_TOOLKIT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/sbe_plugin.cpp)
surfscout_add_plugin_library(surfscout_sbe_toolkit SOURCES ${SBE_TOOLKIT_SOURCES})
target_include_directories(surfscout_sbe_toolkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)

surfscout_add_plugin(surfscout_sbe SOURCES src/sbe_plugin.cpp LIBRARIES surfscout_sbe_toolkit)

if(SURFSCOUT_BUILD_TESTS)
  # The toolkit's tests share the hand-made worlds of tests/toolkit_fixtures.
  set(SBE_TOOLKIT_TESTS sampling_test lazy_tour_test frontier_cover_test)
  foreach(test ${SBE_TOOLKIT_TESTS} sectors_test explorer_test)
    set(sources tests/${test}.cpp)
    if(test IN_LIST SBE_TOOLKIT_TESTS)
      list(APPEND sources tests/toolkit_fixtures.cpp)
    endif()
    surfscout_add_gtest(${test} SOURCES ${sources}
      LIBRARIES surfscout_sbe_toolkit surfscout_sim surfscout_testing
      DEPENDS surfscout_sbe surfscout_two_opt surfscout_gtsp_two_opt surfscout_nlopt_refined
              surfscout_rrt surfscout_octomap surfscout_fcl)
  endforeach()
endif()
if(SURFSCOUT_BUILD_BENCHMARKS)
  # The inspection tours planSurfaceTour builds with gtsp_two_opt and
  # nlopt_refined, on a mapped building with the fcl checker: run by hand.
  surfscout_add_benchmark(inspection_tour_benchmark
    SOURCES benchmarks/inspection_tour_benchmark.cpp
    LIBRARIES surfscout_sbe_toolkit surfscout_sim surfscout_testing
    DEPENDS surfscout_gtsp_two_opt surfscout_nlopt_refined surfscout_fcl)
endif()
