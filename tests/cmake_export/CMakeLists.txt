add_test(NAME cmake_export.out_of_tree_plugin
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_cmake_export_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cmake_export.out_of_tree_plugin PROPERTIES LABELS cmake_export TIMEOUT 600
                     RUN_SERIAL TRUE)

# The SDK boundary: a plugin that includes or calls the referee does not build.
add_test(NAME cmake_export.sdk_boundary
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_boundary_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cmake_export.sdk_boundary PROPERTIES LABELS cmake_export TIMEOUT 300
                     RUN_SERIAL TRUE)

# A misspelled surfscout_add_plugin keyword is a configure error naming it.
add_test(NAME cmake_export.misspelled_keyword
         COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/misspelled_keyword
                 -B ${CMAKE_CURRENT_BINARY_DIR}/misspelled_keyword
                 -DSURFSCOUT_PLUGIN_CMAKE=${PROJECT_SOURCE_DIR}/cmake/SurfscoutPlugin.cmake)
set_tests_properties(cmake_export.misspelled_keyword PROPERTIES LABELS cmake_export
                     PASS_REGULAR_EXPRESSION "unexpected arguments 'SOURSES;my_plugin.cpp'")
