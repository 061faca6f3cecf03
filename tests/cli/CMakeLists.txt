# End-to-end checks of the pore2field program: exit codes, messages, files written.
# Each case is one function of cli_cases.sh, run in a fresh temporary folder.
set(_cases
  version help no_subcommand bad_option missing_file
  validate_example validate_unknown_key validate_bad_unit validate_negative validate_malformed
  run_writes_outputs run_coupled_with_amg run_keeps_existing_result_on_failure
  pack_writes_packing pack_unreachable_porosity pack_backs_off_crushed_sphere pack_unstable_time_step run_restart_continues info_describes_packing info_rejects_text_file
  perm_reads_text_packing pack_periodic_then_tensor shear_periodic_cell seepage_periodic_cell killed_runs_keep_outputs full_disk_and_unwritable_folder mutated_files_refused upgrade_old_hdf5 readme_commands perm_warns_outside_model_range perm_json_and_output perm_rejects_bad_options perm_rejects_malformed_text perm_degenerate_packings progress_bar_on_terminal progress_lines_without_terminal
  quiet_hides_progress)
# Full-size runs of the example configurations: Release suite only (the sanitizer suite runs the
# same code on the shortened configurations of the `config example` tests).
if(NOT P2F_SANITIZE)
  list(APPEND _cases config_comment_commands)
endif()
if(TARGET p2f_lbm)
  list(APPEND _cases perm_lbm_json_and_fields perm_lbm_walls perm_lbm_mpi_same_K)
else()
  list(APPEND _cases perm_lbm_names_missing_palabos)
endif()
# Every example configuration, shortened, one test each (config_example).
file(GLOB _configs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/*.yaml)
foreach(_f IN LISTS _configs)
  get_filename_component(_name ${_f} NAME_WE)
  add_test(NAME "cli: config example ${_name}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_cases.sh config_example $<TARGET_FILE:pore2field>
                   ${PROJECT_SOURCE_DIR} ${_f})
  set_tests_properties("cli: config example ${_name}" PROPERTIES TIMEOUT 300)
endforeach()
foreach(_c IN LISTS _cases)
  add_test(NAME "cli: ${_c}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_cases.sh ${_c} $<TARGET_FILE:pore2field>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties("cli: ${_c}" PROPERTIES TIMEOUT 300)
endforeach()
# 800 mutants, one process each: 30 s in Release, 5-7 minutes under AddressSanitizer (each
# refusal of a damaged HDF5 file symbolises the library's suppressed leaks).
set_tests_properties("cli: mutated_files_refused" PROPERTIES TIMEOUT 900)
