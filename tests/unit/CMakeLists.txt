# Every *_test.cpp here is one gtest executable linked against the core.
file(GLOB SURFSCOUT_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
include(GoogleTest)

# The conformance suites' test doubles (a dense GridMap, a predicate checker),
# for unit tests of core pieces that need a map without a map plugin.
add_library(surfscout_test_doubles STATIC
            ${PROJECT_SOURCE_DIR}/core/conformance/src/grid_map_double.cpp)
target_compile_options(surfscout_test_doubles PRIVATE ${SURFSCOUT_WARNINGS})
target_include_directories(surfscout_test_doubles PUBLIC
                           ${PROJECT_SOURCE_DIR}/core/conformance/src
                           ${PROJECT_SOURCE_DIR}/core/conformance/include)
target_link_libraries(surfscout_test_doubles PUBLIC surfscout_core)

foreach(src ${SURFSCOUT_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${SURFSCOUT_WARNINGS})
  target_link_libraries(${name} PRIVATE surfscout_core surfscout_test_doubles GTest::gtest_main
                                        GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    SURFSCOUT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    SURFSCOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SURFSCOUT_PLUGIN_DIR="${SURFSCOUT_PLUGIN_OUTPUT_DIR}"
    SURFSCOUT_TEST_PLUGIN_DIR="${SURFSCOUT_TEST_PLUGIN_DIR}")
  add_dependencies(${name} test_good test_abi_mismatch test_missing_register
                   test_throwing_register test_duplicate_rrt test_bad_interface
                   test_builtin_clash test_throwing_sampler test_default_cycle
                   test_printing_register)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()

# The eval command lives in the surfscout executable, not in a library: its
# test compiles its source.
target_sources(eval_command_test PRIVATE ${PROJECT_SOURCE_DIR}/core/tools/eval_command.cpp)
target_include_directories(eval_command_test PRIVATE ${PROJECT_SOURCE_DIR}/core/tools)
target_link_libraries(eval_command_test PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)

# The registry tests build plugins from the host tests' minimal sampler.
target_include_directories(plugin_host_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/plugins)
