# Internal helpers of the surfscout tree (not installed).
#
# surfscout_add_subsystem(NAME [PUBLIC dep...] [PRIVATE dep...] [EXPORT])
#   Builds core/NAME/src/*.cpp into libsurfscout_NAME.so with the public
#   headers of core/NAME/include. Only what is listed links: the dependency
#   rules of docs/architecture.md are these lists. EXPORT puts the library in
#   the installed CMake package (the SDK and the testing library only); the
#   others are installed as binaries the tools need, without their headers.
function(surfscout_add_subsystem name)
  cmake_parse_arguments(ARG "EXPORT" "" "PUBLIC;PRIVATE" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "surfscout_add_subsystem(${name}): unexpected '${ARG_UNPARSED_ARGUMENTS}'")
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  set(target surfscout_${name})
  add_library(${target} SHARED ${sources})
  add_library(surfscout::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${target} EXPORT_NAME ${name}
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  target_compile_options(${target} PRIVATE ${SURFSCOUT_WARNINGS})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  if(ARG_EXPORT)
    # A sanitized SDK needs sanitized plugins (the sanitizer's runtime must
    # come first): the flags go to whatever links the installed package.
    target_compile_options(${target} INTERFACE "$<INSTALL_INTERFACE:${SURFSCOUT_SANITIZE_FLAGS}>")
    target_link_options(${target} INTERFACE "$<INSTALL_INTERFACE:${SURFSCOUT_SANITIZE_FLAGS}>")
    install(TARGETS ${target} EXPORT surfscoutTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/surfscout
            DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  else()
    install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endif()
endfunction()

# surfscout_add_gtest(NAME SOURCES src... [LIBRARIES lib...] [DEPENDS target...])
#   One GoogleTest executable, discovered by CTest with the `unit` label. It
#   may link any subsystem: tests are the referee's, not plugins. The plugin
#   libraries it loads at run time go in DEPENDS.
function(surfscout_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;DEPENDS" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS OR NOT ARG_SOURCES)
    message(FATAL_ERROR "surfscout_add_gtest(${name}): SOURCES required; unexpected "
                        "'${ARG_UNPARSED_ARGUMENTS}'")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${SURFSCOUT_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    SURFSCOUT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    SURFSCOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SURFSCOUT_PLUGIN_DIR="${SURFSCOUT_PLUGIN_OUTPUT_DIR}")
  if(ARG_DEPENDS)
    add_dependencies(${name} ${ARG_DEPENDS})
  endif()
  include(GoogleTest)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# surfscout_add_benchmark(NAME SOURCES src... [LIBRARIES lib...] [DEPENDS target...])
#   A benchmark executable (bin/NAME), run by hand: timing never goes in tests.
function(surfscout_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${SURFSCOUT_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES})
  target_compile_definitions(${name} PRIVATE
    SURFSCOUT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    SURFSCOUT_PLUGIN_DIR="${SURFSCOUT_PLUGIN_OUTPUT_DIR}")
  if(ARG_DEPENDS)
    add_dependencies(${name} ${ARG_DEPENDS})
  endif()
endfunction()
