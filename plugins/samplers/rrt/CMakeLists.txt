surfscout_add_plugin(surfscout_rrt SOURCES src/rrt_sampler.cpp)
