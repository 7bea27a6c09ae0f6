# surfscout_add_plugin with a misspelled keyword: configuring must fail and
# name the argument (tests/cmake_export/CMakeLists.txt checks the message).
cmake_minimum_required(VERSION 3.25)
project(misspelled_keyword LANGUAGES CXX)
include(${SURFSCOUT_PLUGIN_CMAKE})
surfscout_add_plugin(my_plugin SOURSES my_plugin.cpp)
