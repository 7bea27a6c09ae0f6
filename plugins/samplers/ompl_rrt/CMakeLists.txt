# Debian's OMPL config defines variables only, no imported target; its link
# line needs the Boost serialization, filesystem and system -dev packages.
find_package(ompl REQUIRED)

surfscout_add_plugin(surfscout_ompl_rrt
  SOURCES src/ompl_sampler.cpp
  LIBRARIES ${OMPL_LIBRARIES})
# OMPL's headers are not -Wpedantic clean: include them as system headers.
target_include_directories(surfscout_ompl_rrt SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

if(SURFSCOUT_BUILD_TESTS)
  surfscout_add_gtest(ompl_sampler_test SOURCES tests/ompl_sampler_test.cpp
                      LIBRARIES surfscout_host DEPENDS surfscout_ompl_rrt)
endif()
