# The Python package `segue` (docs/python.md): the extension module segue._segue (pybind11, on the
# SDK's static libraries) and the pure-Python part (segue/__init__.py, the .pyi stub), laid out in
# ${CMAKE_BINARY_DIR}/python/segue so that PYTHONPATH=build/python imports it; `cmake --install`
# puts the same folder into <prefix>/${SEGUE_PYTHON_INSTALL_DIR}.
set(segue_python_out ${CMAKE_BINARY_DIR}/python/segue)

pybind11_add_module(segue_python MODULE src/module.cpp src/python_skill.cpp src/convert.cpp)
target_link_libraries(segue_python PRIVATE segue::sdk fmt::fmt nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
set_target_properties(segue_python PROPERTIES
  OUTPUT_NAME _segue
  LIBRARY_OUTPUT_DIRECTORY ${segue_python_out})
segue_strict_warnings(segue_python)

# Where the installed module finds its prefix's plugins and `segue` (the out-of-process scanner),
# relative to its own folder; and the build tree's `segue`.
set(SEGUE_PYTHON_INSTALL_DIR
    ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages
    CACHE STRING "Where `cmake --install` puts the Python package (relative to the prefix)")
set(segue_python_install_full ${CMAKE_INSTALL_PREFIX}/${SEGUE_PYTHON_INSTALL_DIR}/segue)
file(RELATIVE_PATH segue_plugins_from_module ${segue_python_install_full} ${SEGUE_INSTALL_PLUGIN_DIR})
file(RELATIVE_PATH segue_cli_from_module ${segue_python_install_full} ${CMAKE_INSTALL_FULL_BINDIR}/segue)
target_compile_definitions(segue_python PRIVATE
  SEGUE_VERSION_STRING="${PROJECT_VERSION}"
  SEGUE_PLUGINS_FROM_MODULE="${segue_plugins_from_module}"
  SEGUE_CLI_FROM_MODULE="${segue_cli_from_module}"
  SEGUE_BUILD_DIR="${CMAKE_BINARY_DIR}"
  SEGUE_BUILD_CLI="$<TARGET_FILE:segue>")
# The build's `segue` scans plugin libraries for the module (a crashing library cannot take the
# interpreter down) and its plugins are what the module finds.
add_dependencies(segue_python segue)
get_property(segue_plugin_dirs DIRECTORY ${PROJECT_SOURCE_DIR}/plugins PROPERTY SUBDIRECTORIES)
foreach(dir ${segue_plugin_dirs})
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target ${targets})
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "MODULE_LIBRARY")
      add_dependencies(segue_python ${target})
    endif()
  endforeach()
endforeach()

foreach(file __init__.py __init__.pyi py.typed)
  configure_file(segue/${file} ${segue_python_out}/${file} COPYONLY)
endforeach()

install(TARGETS segue_python LIBRARY DESTINATION ${SEGUE_PYTHON_INSTALL_DIR}/segue)
install(FILES segue/__init__.py segue/__init__.pyi segue/py.typed
        DESTINATION ${SEGUE_PYTHON_INSTALL_DIR}/segue)
