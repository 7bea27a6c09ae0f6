# An out-of-tree surfscout plugin: built against an installed SDK only.
cmake_minimum_required(VERSION 3.25)
project(uniform_sampler LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
include(CTest)
find_package(surfscout REQUIRED)
surfscout_add_plugin(uniform_sampler SOURCES uniform_sampler.cpp)
