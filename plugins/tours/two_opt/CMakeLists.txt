surfscout_add_plugin(surfscout_two_opt SOURCES src/two_opt.cpp)
