# Deliberately good and broken plugin libraries for the plugin host's tests.
# They are built with add_library(MODULE), not surfscout_add_plugin(): they
# must stay out of the plugin folder and out of the conformance runs.
set(SURFSCOUT_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/test_plugins PARENT_SCOPE)
foreach(name good abi_mismatch missing_register throwing_register duplicate_rrt bad_interface
             builtin_clash throwing_sampler default_cycle printing_register)
  add_library(test_${name} MODULE ${name}.cpp)
  target_link_libraries(test_${name} PRIVATE surfscout_sdk)
  target_compile_options(test_${name} PRIVATE ${SURFSCOUT_WARNINGS})
  set_target_properties(test_${name} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test_plugins)
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/test_plugins/libnot_a_library.so "this is not an ELF file\n")
