# Plugins that reach past the SDK: each must fail to build through
# surfscout_add_plugin() (tests/cmake_export/run_boundary_test.sh checks the
# reason). BOUNDARY_CASE picks the source:
#   includes_ground_truth  includes the referee's header, as a planner
#                          wanting the true free space would
#   declares_ground_truth  declares a referee function (eval's areaInBox)
#                          by hand and calls it
cmake_minimum_required(VERSION 3.25)
project(boundary LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(surfscout REQUIRED)
set(BOUNDARY_CASE "" CACHE STRING "includes_ground_truth or declares_ground_truth")
if(BOUNDARY_CASE STREQUAL "includes_ground_truth")
  surfscout_add_plugin(cheating_planner SOURCES includes_ground_truth.cpp)
elseif(BOUNDARY_CASE STREQUAL "declares_ground_truth")
  surfscout_add_plugin(cheating_planner SOURCES declares_ground_truth.cpp)
else()
  message(FATAL_ERROR "BOUNDARY_CASE '${BOUNDARY_CASE}': expected includes_ground_truth or "
                      "declares_ground_truth")
endif()
