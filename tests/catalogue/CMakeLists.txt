# The catalogue of malformed inputs (catalogue.json, docs/robustness.md): the real `segue` CLI on each
# entry must exit 2 with the entry's exact one-line error and leave no output behind; manifests that
# are JSON are also judged by docs/manifest.schema.json with Debian's python3-jsonschema.
find_program(SEGUE_TEST_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SEGUE_TEST_PYTHON3)
  find_program(SEGUE_TEST_PYTHON3 NAMES python3 REQUIRED)
endif()

add_test(NAME catalogue
  COMMAND ${SEGUE_TEST_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_catalogue.py
          --segue $<TARGET_FILE:segue>
          --source-dir ${PROJECT_SOURCE_DIR}
          --schema ${PROJECT_SOURCE_DIR}/docs/manifest.schema.json
          --work ${CMAKE_CURRENT_BINARY_DIR}/work)
# Two 100 MB inputs, and every entry a process of its own (slower under the sanitizers).
set_tests_properties(catalogue PROPERTIES LABELS "catalogue;cli" TIMEOUT 900)
