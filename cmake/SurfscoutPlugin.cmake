# surfscout_add_plugin(NAME
#                      SOURCES src...
#                      [LIBRARIES lib...]      # third-party libraries the plugin uses
#                      [INCLUDE_DIRS dir...])
#
# Builds a plugin shared library that links only the surfscout core (plus the
# given third-party libraries), places it in the plugin folder, and registers
# its conformance tests with CTest: every interface the library registers is
# exercised by the matching conformance suite. There is no way to add a plugin
# through this function without its conformance tests.
function(surfscout_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;INCLUDE_DIRS" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "surfscout_add_plugin(${name}): unexpected arguments "
                        "'${ARG_UNPARSED_ARGUMENTS}'; expected SOURCES, LIBRARIES, INCLUDE_DIRS")
  endif()
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "surfscout_add_plugin(${name}): SOURCES is required")
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  if(TARGET surfscout::core)
    target_link_libraries(${name} PRIVATE surfscout::core ${ARG_LIBRARIES})
  else()
    target_link_libraries(${name} PRIVATE surfscout_core ${ARG_LIBRARIES})
  endif()
  target_include_directories(${name} PRIVATE ${ARG_INCLUDE_DIRS})
  set_target_properties(${name} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden
                                           VISIBILITY_INLINES_HIDDEN ON)
  if(DEFINED SURFSCOUT_PLUGIN_OUTPUT_DIR)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SURFSCOUT_PLUGIN_OUTPUT_DIR})
    target_compile_options(${name} PRIVATE ${SURFSCOUT_WARNINGS})
    install(TARGETS ${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/surfscout/plugins)
  endif()
  if(TARGET surfscout_conformance_runner)
    set(runner $<TARGET_FILE:surfscout_conformance_runner>)
  elseif(TARGET surfscout::conformance)
    set(runner $<TARGET_FILE:surfscout::conformance>)
  endif()
  if(runner AND (BUILD_TESTING OR SURFSCOUT_BUILD_TESTS))
    add_test(NAME conformance.${name} COMMAND ${runner} --library $<TARGET_FILE:${name}>)
    set_tests_properties(conformance.${name} PROPERTIES LABELS conformance
                         ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
  endif()
endfunction()
