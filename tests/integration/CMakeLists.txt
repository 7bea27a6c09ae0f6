# Integration tests: the CLI end to end.
foreach(case version plugins validate_five_mistakes validate_configs bad_set bad_mesh missing_config
     run_quick)
  add_test(NAME cli.${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${case} $<TARGET_FILE:surfscout>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${case} PROPERTIES LABELS integration TIMEOUT 300)
endforeach()

# docs/configuration.md must match what the plugins declare.
add_test(NAME docs.configuration_current
         COMMAND sh -c "${PROJECT_SOURCE_DIR}/scripts/gen-config-docs $<TARGET_FILE:surfscout> | diff -u ${PROJECT_SOURCE_DIR}/docs/configuration.md - && echo 'docs/configuration.md is current'")
set_tests_properties(docs.configuration_current PROPERTIES LABELS integration)

# Full runs on the built-in and the real scenes (minutes each): `ctest -L slow`.
foreach(config plant_rh_nbv powerplant_rh_nbv plant_pattern powerplant_pattern)
  add_test(NAME slow.${config}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/acceptance_run.sh $<TARGET_FILE:surfscout>
                   ${PROJECT_SOURCE_DIR}/configs/${config}.yaml)
  set_tests_properties(slow.${config} PROPERTIES LABELS slow TIMEOUT 3600 SKIP_RETURN_CODE 77
                       ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endforeach()
