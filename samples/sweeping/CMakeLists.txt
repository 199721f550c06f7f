# The bimanual sweeping sample (README.md of this folder): the demonstration generator, and the
# tests that it reproduces the committed data, that `segue fit` reproduces the committed skills, and
# that run.sh meets the sample's targets.
add_executable(sweeping_generate_demos generate_demos.cpp)
target_link_libraries(sweeping_generate_demos PRIVATE segue::robot Eigen3::Eigen fmt::fmt
                      nlohmann_json::nlohmann_json)
segue_strict_warnings(sweeping_generate_demos)

find_package(Python3 COMPONENTS Interpreter)
if(SEGUE_BUILD_TESTS AND Python3_Interpreter_FOUND)
  # Regenerating the demonstrations gives the committed files byte for byte.
  add_test(NAME "sample sweeping: generator reproduces data/"
           COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:sweeping_generate_demos>
                   -DURDF=${PROJECT_SOURCE_DIR}/samples/robots/atlas_v3_no_head.urdf
                   -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -DOUT=${CMAKE_CURRENT_BINARY_DIR}/regenerated
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_generated.cmake)
  set_tests_properties("sample sweeping: generator reproduces data/" PROPERTIES LABELS "sample")
  # skills/ is `segue fit` output: refitting it from data/ gives the committed files byte for byte.
  add_test(NAME "sample sweeping: segue fit reproduces skills/"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/refit_skills.sh $<TARGET_FILE:segue>
                   ${CMAKE_CURRENT_BINARY_DIR}/refitted)
  set_tests_properties("sample sweeping: segue fit reproduces skills/"
                       PROPERTIES LABELS "sample;regenerate")
  # The VMPs' state phase on the right arm with diagonal W reproduces subject 2 about as well as the
  # task phase (it stalled before the output's lead, docs/results.md "With the state phase"): 3
  # diagonal trainings, ~20 s.
  add_test(NAME "sample sweeping: the state phase does not stall (right arm, diagonal W)"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/state_phase.sh
                   ${CMAKE_CURRENT_BINARY_DIR}/state_stall --check-stall)
  set_tests_properties("sample sweeping: the state phase does not stall (right arm, diagonal W)"
                       PROPERTIES LABELS "sample" TIMEOUT 300 ENVIRONMENT "SEGUE=$<TARGET_FILE:segue>")
  # run.sh trains and runs both arms' models (diagonal, full, baseline W) once; two tests check it.
  set(sweeping_run ${CMAKE_CURRENT_BINARY_DIR}/run)
  add_test(NAME "sample sweeping: full W reproduces subject 2 2x better than diagonal W"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${sweeping_run} --check)
  set_tests_properties("sample sweeping: full W reproduces subject 2 2x better than diagonal W"
                       PROPERTIES LABELS "sample;slow" TIMEOUT 600 FIXTURES_SETUP sweeping_run
                       ENVIRONMENT "SEGUE=$<TARGET_FILE:segue>;GENERATOR=$<TARGET_FILE:sweeping_generate_demos>")
  # Known miss (docs/results.md, "Bimanual sweeping"): the weights do not cross within 2 % of
  # subject 2's transitions; labelled "bug" like the other tests that fail until fixed.
  add_test(NAME "sample sweeping: transitions within 2 % of subject 2's"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_targets.py ${sweeping_run}
                   transitions)
  # WILL_FAIL: the check script exits non-zero while the target is missed, which this test expects;
  # once the target is met the test fails, and WILL_FAIL (and this note) must go.
  set_tests_properties("sample sweeping: transitions within 2 % of subject 2's"
                       PROPERTIES LABELS "sample;slow;bug" FIXTURES_REQUIRED sweeping_run
                                  WILL_FAIL TRUE)
endif()
