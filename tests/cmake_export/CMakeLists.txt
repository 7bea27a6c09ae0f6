add_test(NAME cmake_export.out_of_tree_plugin
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_cmake_export_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cmake_export.out_of_tree_plugin PROPERTIES LABELS cmake_export TIMEOUT 600
                     RUN_SERIAL TRUE)
