# Bundled skill plugins: each a MODULE library built only against sdk/include (segue::abi and the
# header-only authoring helper), exporting nothing but `segue_entry`.
file(GLOB plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${plugin_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
