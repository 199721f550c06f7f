# The manifest schema against `segue validate` (python3-jsonschema as the oracle), and the HTML report
# rendered by a real browser (headless Chromium). Both use Debian's /usr/bin/python3 when present, so
# that the oracle is Debian's python3-jsonschema, not whatever a virtualenv puts first on PATH.
find_program(SEGUE_TEST_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SEGUE_TEST_PYTHON3)
  find_program(SEGUE_TEST_PYTHON3 NAMES python3 REQUIRED)
endif()

# samples/skill_template's plugin, built here so that its task.json validates like the other samples.
segue_add_plugin(report_reach_skill ${PROJECT_SOURCE_DIR}/samples/skill_template/src/reach_skill.cpp)
target_link_libraries(report_reach_skill PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(report_reach_skill PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/template_plugin)

add_test(NAME "report: manifest schema agrees with segue validate"
  COMMAND ${SEGUE_TEST_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_manifests.py
          --segue $<TARGET_FILE:segue>
          --schema ${PROJECT_SOURCE_DIR}/docs/manifest.schema.json
          --source-dir ${PROJECT_SOURCE_DIR}
          --catalogue ${CMAKE_CURRENT_SOURCE_DIR}/catalogue.json
          --work ${CMAKE_CURRENT_BINARY_DIR}/schema
          --plugin-path $<TARGET_FILE:report_reach_skill>)

# The browser the report test renders with, and the three.js the 3-D view inlines; the set-up
# (.ci/bootstrap) installs Debian's chromium and libjs-three when one is missing, and fails without
# root or sudo.
add_test(NAME "report: browser set-up"
  COMMAND sh -c "{ command -v chromium && test -r /usr/share/javascript/three/three.min.js; } >/dev/null \
|| ${PROJECT_SOURCE_DIR}/.ci/bootstrap")
set_tests_properties("report: browser set-up" PROPERTIES FIXTURES_SETUP segue_chromium)

# Plots whose labels are hard to fit (the report's SvgPlot), appended to the pages the browser checks.
add_executable(report_label_stress label_stress.cpp)
target_include_directories(report_label_stress PRIVATE ${PROJECT_SOURCE_DIR}/sdk/src/report)
target_link_libraries(report_label_stress PRIVATE segue::report)
segue_strict_warnings(report_label_stress)

add_test(NAME "report: renders in headless Chromium"
  COMMAND ${SEGUE_TEST_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_report.py
          --segue $<TARGET_FILE:segue>
          --manifest ${PROJECT_SOURCE_DIR}/samples/pick_and_place/teacher_diagonal.json
          --work ${CMAKE_CURRENT_BINARY_DIR}/render
          --screenshot ${CMAKE_CURRENT_BINARY_DIR}/report_screenshot.png
          --stress $<TARGET_FILE:report_label_stress>)
set_tests_properties("report: renders in headless Chromium" PROPERTIES
  FIXTURES_REQUIRED segue_chromium TIMEOUT 600)

# A URDF robot (the pouring sample's WAM, its manual sequence: no training): the 3-D view drawn with
# WebGL (SwiftShader), its phase slider and mouse orbit, the joint frames against trajectory.csv.
# (The other test's probe page proves that the console check sees messages; the flags are the same.)
add_test(NAME "report: URDF robot's 3-D view in headless Chromium"
  COMMAND ${SEGUE_TEST_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_report.py
          --segue $<TARGET_FILE:segue>
          --manifest ${PROJECT_SOURCE_DIR}/samples/pouring/pouring_diagonal.json --manual --skip-probe
          --work ${CMAKE_CURRENT_BINARY_DIR}/render_urdf
          --screenshot ${CMAKE_CURRENT_BINARY_DIR}/report_urdf_screenshot.png)
set_tests_properties("report: URDF robot's 3-D view in headless Chromium" PROPERTIES
  FIXTURES_REQUIRED segue_chromium TIMEOUT 600)

# Everyday ergonomics: every command's help shows at least one example.
add_test(NAME "report: every command's --help has an example"
  COMMAND sh -c "commands=$($<TARGET_FILE:segue> --help | awk '/^  [a-z]/ && $1 != \"help\" {print $1}'); \
[ -n \"$commands\" ] || { echo 'no commands listed by segue --help'; exit 1; }; status=0; \
for c in $commands; do $<TARGET_FILE:segue> $c --help | grep -q '^example: segue' \
|| { echo \"segue $c --help: no 'example: segue ...' line\"; status=1; }; done; exit $status")
