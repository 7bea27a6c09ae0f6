# Debian's libnlopt-dev: NLopt 2.7, imported target NLopt::nlopt (C API).
find_package(NLopt REQUIRED)

surfscout_add_plugin(surfscout_nlopt_refined
  SOURCES nlopt_refined.cpp
  LIBRARIES NLopt::nlopt)
