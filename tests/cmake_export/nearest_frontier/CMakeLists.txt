# An out-of-tree surfscout planner: built against an installed SDK only.
cmake_minimum_required(VERSION 3.25)
project(nearest_frontier LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
include(CTest)
find_package(surfscout REQUIRED)
surfscout_add_plugin(nearest_frontier SOURCES nearest_frontier.cpp)
