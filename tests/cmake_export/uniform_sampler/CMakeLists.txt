# An out-of-tree surfscout plugin: built against an installed SDK only.
cmake_minimum_required(VERSION 3.25)
project(uniform_sampler LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
include(CTest)
find_package(surfscout REQUIRED)
surfscout_add_plugin(uniform_sampler SOURCES uniform_sampler.cpp)

# Its own unit test, linking the installed testing library (test doubles).
if(BUILD_TESTING)
  add_executable(uniform_sampler_test uniform_sampler_test.cpp uniform_sampler.cpp)
  target_link_libraries(uniform_sampler_test PRIVATE surfscout::testing GTest::gtest_main)
  add_test(NAME uniform_sampler_test COMMAND uniform_sampler_test)
endif()
