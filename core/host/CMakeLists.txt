# Plugin loading, config validation, the error classes and exit codes.
surfscout_add_subsystem(host PUBLIC surfscout_sdk yaml-cpp PRIVATE ${CMAKE_DL_LIBS})
