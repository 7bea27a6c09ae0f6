# Debian's libnlopt-dev: NLopt 2.7, imported target NLopt::nlopt (C API).
find_package(NLopt REQUIRED)

surfscout_add_plugin(surfscout_nlopt_refined
  SOURCES src/nlopt_refined.cpp
  LIBRARIES NLopt::nlopt)

if(SURFSCOUT_BUILD_TESTS)
  surfscout_add_gtest(nlopt_refined_test SOURCES tests/nlopt_refined_test.cpp
    LIBRARIES surfscout_host
    DEPENDS surfscout_two_opt surfscout_gtsp_two_opt surfscout_nlopt_refined)
endif()
