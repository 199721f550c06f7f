# Files and inputs (docs/robustness.md "Files and inputs"): the output commit (planted symlinks,
# device nodes and FIFOs at -o, concurrent runs, a kill between renames, a full disk, a signal) and
# the input opener (FIFOs, /dev/zero, huge files), through the real binary. Faults come from the
# LD_PRELOAD shim tests/support/fail_io.c and ulimit; ctest label "files".
add_library(segue_test_fail_io MODULE ${PROJECT_SOURCE_DIR}/tests/support/fail_io.c)
target_link_libraries(segue_test_fail_io PRIVATE ${CMAKE_DL_LIBS})
segue_strict_warnings(segue_test_fail_io)
foreach(case symlink_at_temporary symlink_at_output device_at_output fifo_at_output
             foreign_folder_at_output concurrent_runs kill_between_renames no_rename_exchange dot_output
             rename_fails full_disk
             free_space signal_mid_write fifo_input huge_input many_skills)
  add_test(NAME "files: ${case}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/files_test.sh $<TARGET_FILE:segue>
                   $<TARGET_FILE:segue_test_fail_io> ${PROJECT_SOURCE_DIR}/samples
                   ${CMAKE_CURRENT_BINARY_DIR}/work ${case})
  set_tests_properties("files: ${case}" PROPERTIES LABELS "files;cli" TIMEOUT 120
                       ENVIRONMENT "SEGUE_SANITIZE=$<BOOL:${SEGUE_SANITIZE}>")
endforeach()
