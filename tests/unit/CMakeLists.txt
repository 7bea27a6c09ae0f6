# Every *_test.cpp here is one gtest executable linked against the core.
file(GLOB SURFSCOUT_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
include(GoogleTest)
foreach(src ${SURFSCOUT_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${SURFSCOUT_WARNINGS})
  target_link_libraries(${name} PRIVATE surfscout_core GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    SURFSCOUT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    SURFSCOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SURFSCOUT_PLUGIN_DIR="${SURFSCOUT_PLUGIN_OUTPUT_DIR}"
    SURFSCOUT_TEST_PLUGIN_DIR="${SURFSCOUT_TEST_PLUGIN_DIR}")
  add_dependencies(${name} test_good test_abi_mismatch test_missing_register
                   test_throwing_register test_duplicate_rrt test_bad_interface)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()
