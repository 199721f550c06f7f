# Skill library tests (tests/skills): fit + quality targets of ds_lpv, vmp, dmp on generated
# demonstration families, bad-input errors, the demonstration generator, and the plugins' learning
# algorithms and plugins/support as units.
set(skill_plugins segue_ds_lpv segue_vmp segue_ds_diffeo)
foreach(p segue_dmp)
  if(TARGET ${p})
    list(APPEND skill_plugins ${p})
  endif()
endforeach()

# The fit extension header compiles on its own as C11 and C++20 (tests/host only globs abi/*.h).
foreach(lang c cpp)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/abi_ext/fit.${lang}
       CONTENT "#include <segue/abi/ext/fit.h>\ntypedef int segue_header_check_fit;\n")
endforeach()
add_test(NAME abi.ext_fit_h_compiles_as_c11
         COMMAND ${CMAKE_C_COMPILER} -std=c11 -Wall -Wextra -pedantic -Werror -fsyntax-only
                 -I${PROJECT_SOURCE_DIR}/sdk/include ${CMAKE_CURRENT_BINARY_DIR}/abi_ext/fit.c)
add_test(NAME abi.ext_fit_h_compiles_as_cxx20
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -Wall -Wextra -pedantic -Werror -fsyntax-only
                 -I${PROJECT_SOURCE_DIR}/sdk/include ${CMAKE_CURRENT_BINARY_DIR}/abi_ext/fit.cpp)

add_executable(generate_demos generate_demos.cpp)
segue_strict_warnings(generate_demos)

add_executable(test_skills test_main.cpp test_skills.cpp test_ds_diffeo.cpp test_vmp_phase.cpp)
target_link_libraries(test_skills PRIVATE segue::host Catch2::Catch2 nlohmann_json::nlohmann_json
                                          segue_ds_diffeo_learning)
target_compile_definitions(test_skills PRIVATE SEGUE_BUILD_PLUGIN_DIR="${SEGUE_BUILD_PLUGIN_DIR}"
                                              SEGUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
segue_strict_warnings(test_skills)
add_dependencies(test_skills ${skill_plugins})
catch_discover_tests(test_skills TEST_PREFIX "skills.")

# The learning algorithms (GMM EM, Lyapunov fit, RBF fit, LWR) and plugins/support, linked directly.
add_executable(test_skill_learning test_main.cpp test_learning.cpp test_shapes.cpp test_diffeo.cpp)
target_link_libraries(test_skill_learning PRIVATE segue_ds_lpv_learning segue_vmp_learning segue_ds_diffeo_learning
                                                  segue_dmp_learning segue_plugin_support
                                                  Catch2::Catch2)
segue_strict_warnings(test_skill_learning)
catch_discover_tests(test_skill_learning TEST_PREFIX "skills.")

add_executable(skills_report skills_report.cpp)
target_link_libraries(skills_report PRIVATE segue::host nlohmann_json::nlohmann_json
                                            segue_test_allocator)
target_compile_definitions(skills_report PRIVATE SEGUE_BUILD_PLUGIN_DIR="${SEGUE_BUILD_PLUGIN_DIR}")
segue_strict_warnings(skills_report)
add_dependencies(skills_report ${skill_plugins} segue_ds_linear segue_gripper segue_ds_diffeo)

# segue.dmp and segue.gripper (grasp window, segue.status/1).
if(TARGET segue_dmp)
  add_executable(test_skill_primitives test_main.cpp test_dmp.cpp test_gripper.cpp)
  target_link_libraries(test_skill_primitives PRIVATE segue::host Catch2::Catch2
                                                      nlohmann_json::nlohmann_json)
  target_compile_definitions(test_skill_primitives
                             PRIVATE SEGUE_BUILD_PLUGIN_DIR="${SEGUE_BUILD_PLUGIN_DIR}")
  segue_strict_warnings(test_skill_primitives)
  add_dependencies(test_skill_primitives segue_dmp segue_gripper)
  catch_discover_tests(test_skill_primitives TEST_PREFIX "skills.")
endif()

# segue.vmp's state phase (issue 19 item 5) under the conformance suite: allocation-free evaluate,
# reset reproducibility, determinism, with a state-phase config (the schema's examples run in
# test_conformance's bundled-plugin test).
add_test(NAME "skills.vmp state phase passes segue check-plugin"
         COMMAND $<TARGET_FILE:segue> check-plugin $<TARGET_FILE:segue_vmp> --only-failed --config
                 [[{"dim": 3, "start": [0, 0, 0], "goal": [0.3, 0.1, -0.2], "phase": "state", "via_points": [{"phase": 0.3, "point": [0.3, 0.1, -0.2]}]}]])
# segue.dmp's phase stopping (its own clock slowed by the tracking error) likewise.
if(TARGET segue_dmp)
  add_test(NAME "skills.dmp phase stopping passes segue check-plugin"
           COMMAND $<TARGET_FILE:segue> check-plugin $<TARGET_FILE:segue_dmp> --only-failed --config
                   [[{"dim": 3, "start": [0, 0, 0], "goal": [0.3, 0.1, -0.2], "horizon": 3, "phase_stopping": 400}]])
endif()
