# The host against rogue plugins (docs/robustness.md): libraries whose static constructors throw,
# abort, print, hang or grow without end, and a skill whose evaluate() calls exit(0), sleeps or prints, through the
# real `segue`. Label "rogue": they crash children on purpose, and run in the Release build only
# (.ci/sanitize excludes the label).
set(rogue_dir ${CMAKE_CURRENT_BINARY_DIR}/plugins)
set(rogue_targets "")
foreach(kind ctor_throw ctor_abort ctor_print ctor_hang ctor_grow runtime)
  set(target segue_rogue_${kind})
  segue_add_plugin(${target} rogue_skill.cpp)
  target_link_libraries(${target} PRIVATE nlohmann_json::nlohmann_json)
  string(TOUPPER ${kind} macro)
  target_compile_definitions(${target} PRIVATE ROGUE_${macro} ROGUE_ID="org.segue.rogue.${kind}")
  # Not in the build tree's plugin folder: only these tests load them.
  set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${rogue_dir})
  list(APPEND rogue_targets ${target})
endforeach()
add_custom_target(segue_rogue_plugins DEPENDS ${rogue_targets})

add_test(NAME "rogue: the host survives its plugins"
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_rogue.py $<TARGET_FILE:segue> ${rogue_dir}
                 ${PROJECT_SOURCE_DIR}/samples/pick_and_place ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties("rogue: the host survives its plugins" PROPERTIES LABELS rogue TIMEOUT 300)
