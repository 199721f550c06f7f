# The docs checked against the code (label "docs", not in the ASan job: the doc-block test installs
# the build and builds plugins against the prefix without the sanitizer runtime).
find_program(SEGUE_TEST_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SEGUE_TEST_PYTHON3)
  find_program(SEGUE_TEST_PYTHON3 NAMES python3 REQUIRED)
endif()

# The keys a manifest may hold: the readers' allow lists, docs/manifest.schema.json and the key
# tables of docs/manifest.md and docs/simulation.md, compared (each missing key named).
add_test(NAME "docs: manifest keys in the code, the schema and the docs"
  COMMAND ${SEGUE_TEST_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_keys.py ${PROJECT_SOURCE_DIR})
set_tests_properties("docs: manifest keys in the code, the schema and the docs" PROPERTIES
  LABELS "docs" TIMEOUT 60)

# Every fenced block of every Markdown file: plugins built against the installed SDK and passed
# through `segue check-plugin`, manifests validated, `segue` command lines against their --help,
# or marked <!-- doc-test: skip REASON --> (check_doc_blocks.py lists the conventions).
set(segue_sim_arg "")
if(TARGET segue-sim)
  set(segue_sim_arg --segue-sim $<TARGET_FILE:segue-sim>)
endif()
add_test(NAME "docs: every code block checked or marked"
  COMMAND ${SEGUE_TEST_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_blocks.py
          --segue $<TARGET_FILE:segue> ${segue_sim_arg}
          --source-dir ${PROJECT_SOURCE_DIR} --build-dir ${CMAKE_BINARY_DIR}
          --work ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties("docs: every code block checked or marked" PROPERTIES
  LABELS "docs" TIMEOUT 900)
