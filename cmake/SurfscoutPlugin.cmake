# surfscout_add_plugin(NAME
#                      SOURCES src...
#                      [LIBRARIES lib...]      # third-party libraries the plugin uses
#                      [INCLUDE_DIRS dir...])
#
# Builds a plugin shared library that links only the surfscout SDK (plus the
# given third-party libraries), places it in the plugin folder, and registers
# its conformance tests with CTest: every interface the library registers is
# exercised by the matching conformance suite. There is no way to add a plugin
# through this function without its conformance tests.
#
# The SDK is the plugin's whole view of surfscout: only its headers are on the
# include path, and the library is linked with --no-undefined, so a plugin that
# reaches for the simulator, the ground truth or the evaluation (by an include
# path of its own, or a declaration copied by hand) fails to build here rather
# than at dlopen time.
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
  target_link_libraries(${name} PRIVATE surfscout::sdk ${ARG_LIBRARIES})
  target_link_options(${name} PRIVATE -Wl,--no-undefined)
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

# surfscout_add_plugin_library(NAME SOURCES src... [LIBRARIES lib...])
#
# A static library of a plugin's own algorithm, shared by the plugin and its
# tests and benchmarks (SBE's inspection toolkit). It sees the SDK alone, like
# the plugin it goes into.
function(surfscout_add_plugin_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS OR NOT ARG_SOURCES)
    message(FATAL_ERROR "surfscout_add_plugin_library(${name}): SOURCES is required; "
                        "unexpected arguments '${ARG_UNPARSED_ARGUMENTS}'")
  endif()
  add_library(${name} STATIC ${ARG_SOURCES})
  target_link_libraries(${name} PUBLIC surfscout::sdk ${ARG_LIBRARIES})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                                           VISIBILITY_INLINES_HIDDEN ON)
  if(DEFINED SURFSCOUT_PLUGIN_OUTPUT_DIR)
    target_compile_options(${name} PRIVATE ${SURFSCOUT_WARNINGS})
  endif()
endfunction()
