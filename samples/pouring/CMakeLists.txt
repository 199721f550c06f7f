# The pouring sample (README.md of this folder): the generator reproduces the committed set-ups and
# profiles, and run.sh (demonstrations regenerated and compared, every model trained and run)
# meets the targets check_targets.py asserts.
find_package(Python3 COMPONENTS Interpreter)
if(SEGUE_BUILD_TESTS AND Python3_Interpreter_FOUND)
  add_test(NAME "sample pouring: make_setups.py reproduces setups/ and profiles/"
           COMMAND bash -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/regenerated' && \
'${Python3_EXECUTABLE}' '${CMAKE_CURRENT_SOURCE_DIR}/make_setups.py' --out '${CMAKE_CURRENT_BINARY_DIR}/regenerated' && \
diff -r '${CMAKE_CURRENT_SOURCE_DIR}/setups' '${CMAKE_CURRENT_BINARY_DIR}/regenerated/setups' && \
diff -r '${CMAKE_CURRENT_SOURCE_DIR}/profiles' '${CMAKE_CURRENT_BINARY_DIR}/regenerated/profiles'")
  set_tests_properties("sample pouring: make_setups.py reproduces setups/ and profiles/"
                       PROPERTIES LABELS "sample")
  add_test(NAME "sample pouring: run.sh meets the asserted targets"
           COMMAND bash -c "bash '${CMAKE_CURRENT_SOURCE_DIR}/run.sh' '${CMAKE_CURRENT_BINARY_DIR}/run' && \
'${Python3_EXECUTABLE}' '${CMAKE_CURRENT_SOURCE_DIR}/check_targets.py' '${CMAKE_CURRENT_BINARY_DIR}/run'")
  set_tests_properties("sample pouring: run.sh meets the asserted targets"
                       PROPERTIES LABELS "sample;slow" TIMEOUT 900
                                  ENVIRONMENT "SEGUE=$<TARGET_FILE:segue>")
endif()
