# cli.*: the asmesh command-line tool, driven by cli_test.sh (bash + the built
# tool; python3 to parse JSON; /usr/bin/python3 with matplotlib for plot_mesh).
# One CTest test per case of the driver.
set(_driver ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh)
set(ASMESH_CLI_CASES
  version help
  info_sphere info_levels info_transform info_text info_topology
  shape_particle shape_bumpy shape_ellipsoid shape_usage
  convert_roundtrip convert_draco_exact convert_quantized convert_ascii convert_fields
  plot_mesh
  simulate_files simulate_json simulate_t_end simulate_steady simulate_drops simulate_plots
  simulate_usage simulate_errors simulate_taylor
  error_missing_file error_truncated error_bad_extension error_bad_subdivisions
  error_nonmanifold error_usage error_unwritable error_output_options)
list(APPEND ASMESH_CLI_CASES remesh_sphere remesh_not_converged remesh_usage remesh_features
     info_alpha)
foreach(case ${ASMESH_CLI_CASES})
  add_test(NAME cli.${case} COMMAND bash ${_driver} ${case} $<TARGET_FILE:asmesh_cli>)
endforeach()
list(TRANSFORM ASMESH_CLI_CASES PREPEND cli. OUTPUT_VARIABLE _tests)
set_tests_properties(${_tests} PROPERTIES
  ENVIRONMENT "ASMESH_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp" TIMEOUT 120)
set_tests_properties(cli.plot_mesh cli.simulate_plots PROPERTIES SKIP_RETURN_CODE 77)
# diag.*: tools/diag/asmesh_bem_reference, the independent quadrature of
# docs/validation.md section 5 (BINARY the tool, CLI asmesh for its inputs).
foreach(case diag_bem_reference diag_bem_reference_usage)
  add_test(NAME diag.${case} COMMAND bash ${_driver} ${case}
           $<TARGET_FILE:asmesh_bem_reference> $<TARGET_FILE:asmesh_cli>)
  set_tests_properties(diag.${case} PROPERTIES
    ENVIRONMENT "ASMESH_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp" TIMEOUT 300)
endforeach()
