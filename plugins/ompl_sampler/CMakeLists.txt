# Debian's OMPL config defines variables only, no imported target; its link
# line needs the Boost serialization, filesystem and system -dev packages.
find_package(ompl REQUIRED)

surfscout_add_plugin(surfscout_ompl_sampler
  SOURCES ompl_sampler.cpp
  LIBRARIES ${OMPL_LIBRARIES})
# OMPL's headers are not -Wpedantic clean: include them as system headers.
target_include_directories(surfscout_ompl_sampler SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
