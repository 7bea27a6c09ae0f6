# Tests of the core subsystems, one gtest executable per *_test.cpp; each
# links the subsystems it tests (a plugin's tests live in its folder).
set(test_plugins test_good test_abi_mismatch test_missing_register test_throwing_register
    test_duplicate_rrt test_bad_interface test_builtin_clash test_throwing_sampler
    test_default_cycle test_printing_register)
set(all_plugins surfscout_octomap surfscout_fcl surfscout_tsdf surfscout_poisson
    surfscout_depth_camera surfscout_rrt surfscout_ompl_rrt surfscout_two_opt surfscout_gtsp_two_opt
    surfscout_nlopt_refined surfscout_rh_nbv surfscout_pattern surfscout_sbe)

foreach(entry
    "ply_test surfscout_sdk"
    "tour_test surfscout_sdk"
    "plugin_host_test surfscout_host"
    "config_test surfscout_host"
    "ground_truth_test surfscout_sim"
    "evaluation_test surfscout_sim"
    "scene_test surfscout_sim"
    "robot_test surfscout_sim"
    "collision_audit_test surfscout_sim"
    "sweep_test surfscout_experiments"
    "eval_command_test surfscout_cli")
  separate_arguments(entry)
  list(GET entry 0 name)
  list(GET entry 1 library)
  surfscout_add_gtest(${name} SOURCES ${name}.cpp LIBRARIES ${library}
                      DEPENDS ${test_plugins} ${all_plugins})
  target_compile_definitions(${name} PRIVATE SURFSCOUT_TEST_PLUGIN_DIR="${SURFSCOUT_TEST_PLUGIN_DIR}")
endforeach()

# The registry tests build plugins from the host tests' minimal sampler.
target_include_directories(plugin_host_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/plugins)
