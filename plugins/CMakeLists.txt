# One folder per plugin library.
add_subdirectory(rrt_sampler)
add_subdirectory(rh_nbv)
add_subdirectory(octomap_map)
add_subdirectory(fcl_collision)
add_subdirectory(pattern)
add_subdirectory(tsdf)
add_subdirectory(two_opt)
add_subdirectory(gtsp_two_opt)
