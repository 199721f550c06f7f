# The pouring sample (README.md of this folder): the generator reproduces the committed set-ups and
# profiles, and run.sh (demonstrations regenerated and compared, every model trained and run)
# meets the targets check_targets.py asserts.
# The operator's scripted demonstrations: keyframes of the hand through the SDK's inverse kinematics.
add_executable(pouring_script_demos script_demos.cpp)
target_link_libraries(pouring_script_demos PRIVATE segue::robot segue::geometry Eigen3::Eigen fmt::fmt
                      nlohmann_json::nlohmann_json)
segue_strict_warnings(pouring_script_demos)

find_package(Python3 COMPONENTS Interpreter)
if(SEGUE_BUILD_TESTS AND Python3_Interpreter_FOUND)
  add_test(NAME "sample pouring: make_setups.py reproduces setups/, scripts/ and replayed/"
           COMMAND bash -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/regenerated' && \
'${Python3_EXECUTABLE}' '${CMAKE_CURRENT_SOURCE_DIR}/make_setups.py' --out '${CMAKE_CURRENT_BINARY_DIR}/regenerated' && \
diff -r '${CMAKE_CURRENT_SOURCE_DIR}/setups' '${CMAKE_CURRENT_BINARY_DIR}/regenerated/setups' && \
diff -r '${CMAKE_CURRENT_SOURCE_DIR}/scripts' '${CMAKE_CURRENT_BINARY_DIR}/regenerated/scripts' && \
diff -r '${CMAKE_CURRENT_SOURCE_DIR}/replayed/setups' '${CMAKE_CURRENT_BINARY_DIR}/regenerated/replayed/setups' && \
diff -r '${CMAKE_CURRENT_SOURCE_DIR}/replayed/profiles' '${CMAKE_CURRENT_BINARY_DIR}/regenerated/replayed/profiles'")
  set_tests_properties("sample pouring: make_setups.py reproduces setups/, scripts/ and replayed/"
                       PROPERTIES LABELS "sample")
  # The operator's scripts through the IK give data/ byte for byte (about 2 s).
  add_test(NAME "sample pouring: script_demos reproduces data/"
           COMMAND bash -c "mkdir -p '${CMAKE_CURRENT_BINARY_DIR}/scripted' && cd '${CMAKE_CURRENT_SOURCE_DIR}' && \
for k in 0 1 2 3 4 5 6; do '$<TARGET_FILE:pouring_script_demos>' robots/wam_hand.json scripts/demo_$k.json \
'${CMAKE_CURRENT_BINARY_DIR}/scripted/demo_$k.csv' && cmp data/demo_$k.csv '${CMAKE_CURRENT_BINARY_DIR}/scripted/demo_$k.csv' || exit 1; done")
  set_tests_properties("sample pouring: script_demos reproduces data/" PROPERTIES LABELS "sample")
  # Bad input: exit 2 and one line naming the file and the field; nothing written.
  add_test(NAME "sample pouring: script_demos refuses a malformed script (exit 2, no output)"
           COMMAND bash -c "cd '${CMAKE_CURRENT_BINARY_DIR}' && rm -f bad.csv && \
'${Python3_EXECUTABLE}' -c \"import json; s = json.load(open('${CMAKE_CURRENT_SOURCE_DIR}/scripts/demo_0.json')); s['position'][3]['value'] = [1, 2]; json.dump(s, open('bad_script.json', 'w'))\" && \
'$<TARGET_FILE:pouring_script_demos>' '${CMAKE_CURRENT_SOURCE_DIR}/robots/wam_hand.json' bad_script.json bad.csv 2> bad.err; \
status=$?; cat bad.err; [ $status = 2 ] && grep -q 'bad_script.json: /position/3/value' bad.err && [ ! -e bad.csv ] && [ $(wc -l < bad.err) = 1 ]")
  set_tests_properties("sample pouring: script_demos refuses a malformed script (exit 2, no output)"
                       PROPERTIES LABELS "sample")
  # run.sh once (demonstrations regenerated and compared, every model trained and run), two checks.
  set(pouring_run ${CMAKE_CURRENT_BINARY_DIR}/run)
  add_test(NAME "sample pouring: run.sh meets the smoothness targets"
           COMMAND bash -c "bash '${CMAKE_CURRENT_SOURCE_DIR}/run.sh' '${pouring_run}' && \
'${Python3_EXECUTABLE}' '${CMAKE_CURRENT_SOURCE_DIR}/check_targets.py' '${pouring_run}' smooth")
  set_tests_properties("sample pouring: run.sh meets the smoothness targets"
                       PROPERTIES LABELS "sample;slow" TIMEOUT 1200 FIXTURES_SETUP pouring_run
                                  ENVIRONMENT "SEGUE=$<TARGET_FILE:segue>;GENERATOR=$<TARGET_FILE:pouring_script_demos>")
  # Known miss (docs/results.md, "Pouring"): with the operator's scripted demonstrations, diagonal and
  # full W miss bottle_returned (the hand not yet open when the tool leaves the bottle's place);
  # labelled "bug" like the other tests that fail until fixed. WILL_FAIL: the check script exits
  # non-zero while the target is missed; once it is met this test fails, and WILL_FAIL must go.
  add_test(NAME "sample pouring: diagonal and full W pass every task check"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_targets.py ${pouring_run} task)
  set_tests_properties("sample pouring: diagonal and full W pass every task check"
                       PROPERTIES LABELS "sample;slow;bug" FIXTURES_REQUIRED pouring_run WILL_FAIL TRUE)
endif()
