# The subsystems, in dependency order (docs/architecture.md):
#   sdk <- host, eval;  host + eval <- sim <- experiments <- cli;  sdk <- testing
# Plugins link the sdk alone (cmake/SurfscoutPlugin.cmake).
add_custom_target(surfscout_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${PROJECT_BINARY_DIR}/generated/surfscout/git_revision.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/surfscout/git_revision.hpp
  COMMENT "Recording git revision")

add_subdirectory(sdk)
add_subdirectory(host)
add_subdirectory(eval)
add_subdirectory(sim)
add_subdirectory(experiments)
add_subdirectory(cli)
if(SURFSCOUT_BUILD_TESTS)
  add_subdirectory(testing)
endif()
