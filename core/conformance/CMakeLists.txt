# The conformance suites, installed so out-of-tree plugins run the same tests.
file(GLOB SURFSCOUT_CONFORMANCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(surfscout_conformance_runner ${SURFSCOUT_CONFORMANCE_SOURCES})
set_target_properties(surfscout_conformance_runner PROPERTIES OUTPUT_NAME surfscout-conformance
                      EXPORT_NAME conformance)
target_compile_options(surfscout_conformance_runner PRIVATE ${SURFSCOUT_WARNINGS})
target_include_directories(surfscout_conformance_runner PRIVATE
                           ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(surfscout_conformance_runner PRIVATE surfscout_core GTest::gtest)
install(TARGETS surfscout_conformance_runner EXPORT surfscoutTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/surfscout
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
