# CLI tests of `segue train --checkpoint/--resume`: a resumed training gives a model file
# byte-identical to the uninterrupted one; checkpoints of another task, with other training
# settings, truncated or garbled are refused (exit 2, one line naming the file and field, no model).
# An interrupted training is a real one: segue runs with kill_after_rename.c preloaded, which kills
# it (SIGKILL) right after its Nth checkpoint is renamed into place.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "tests/checkpoint: no python3, the checkpoint tests are skipped")
  return()
endif()
add_library(segue_test_kill_after_rename MODULE kill_after_rename.c)
target_link_libraries(segue_test_kill_after_rename PRIVATE ${CMAKE_DL_LIBS})
segue_strict_warnings(segue_test_kill_after_rename)
foreach(case resume_diagonal_is_byte_identical resume_full_is_byte_identical
             resume_refuses_other_manifest resume_refuses_corrupt_checkpoint)
  add_test(NAME "checkpoint: ${case}"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint_test.py
                   --segue $<TARGET_FILE:segue> --shim $<TARGET_FILE:segue_test_kill_after_rename>
                   --samples ${PROJECT_SOURCE_DIR}/samples/pick_and_place
                   --work ${CMAKE_CURRENT_BINARY_DIR}/work ${case})
  set_tests_properties("checkpoint: ${case}" PROPERTIES LABELS "checkpoint;cli" TIMEOUT 120)
endforeach()
