# Test doubles and the conformance suites, installed so that out-of-tree
# plugins link the same library and run the same suites. The library sees the
# sdk alone; the runner adds the host to load the library under test.
surfscout_add_subsystem(testing EXPORT PUBLIC surfscout_sdk GTest::gtest)

add_executable(surfscout_conformance_runner runner/main.cpp)
set_target_properties(surfscout_conformance_runner PROPERTIES OUTPUT_NAME surfscout-conformance
                      EXPORT_NAME conformance)
target_compile_options(surfscout_conformance_runner PRIVATE ${SURFSCOUT_WARNINGS})
target_link_libraries(surfscout_conformance_runner PRIVATE surfscout_testing surfscout_host GTest::gtest)
install(TARGETS surfscout_conformance_runner EXPORT surfscoutTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
