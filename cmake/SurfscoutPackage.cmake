# Installs the SDK: the sdk and testing libraries with their headers (and no
# other headers: a plugin cannot include the simulator or the referee), the
# tools and the libraries they run on, the conformance runner, the plugins,
# data, and a CMake package so out-of-tree plugins can do
#   find_package(surfscout REQUIRED)
#   surfscout_add_plugin(my_plugin SOURCES my_plugin.cpp)
include(CMakePackageConfigHelpers)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/robots DESTINATION ${CMAKE_INSTALL_DATADIR}/surfscout)
install(EXPORT surfscoutTargets NAMESPACE surfscout::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surfscout)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/surfscoutConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/surfscoutConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surfscout)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/surfscoutConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/surfscoutConfig.cmake
              ${PROJECT_BINARY_DIR}/surfscoutConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/SurfscoutPlugin.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surfscout)
