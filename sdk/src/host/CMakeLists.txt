# Host side of the skill ABI: discovery, loading (Boost.DLL, header-only with std::filesystem),
# descriptor checks, skill instances.
segue_add_library(host
  SOURCES child_process.cpp plugin_library.cpp plugin_registry.cpp plugin_scan.cpp skill_info.cpp skill_instance.cpp isolated_skill.cpp fit.cpp
  DEPENDS Boost::headers fmt::fmt nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# The bundled plugins' install folder relative to the programs' (bin/ → ../lib/segue/plugins): an
# installed `segue` finds its plugins wherever its prefix is moved.
file(RELATIVE_PATH segue_plugin_dir_from_bindir ${CMAKE_INSTALL_FULL_BINDIR} ${SEGUE_INSTALL_PLUGIN_DIR})
target_compile_definitions(segue_host
  PUBLIC BOOST_DLL_USE_STD_FS
  PRIVATE SEGUE_INSTALL_PLUGIN_DIR="${SEGUE_INSTALL_PLUGIN_DIR}"
          SEGUE_PLUGIN_DIR_FROM_BINDIR="${segue_plugin_dir_from_bindir}"
          SEGUE_BUILD_DIR="${CMAKE_BINARY_DIR}"
          SEGUE_BUILD_PLUGIN_DIR="${SEGUE_BUILD_PLUGIN_DIR}"
          SEGUE_VERSION_STRING="${PROJECT_VERSION}")

# The child that runs one isolated skill (isolation.hpp): in the build tree here, installed to
# libexec/segue, found from the install prefix's plugin folder (the program's, or the Python module's).
add_executable(segue-skill-host skill_host_main.cpp)
target_link_libraries(segue-skill-host PRIVATE segue::host)
segue_strict_warnings(segue-skill-host)
file(RELATIVE_PATH segue_skill_host_from_plugin_dir ${SEGUE_INSTALL_PLUGIN_DIR}
     ${CMAKE_INSTALL_FULL_LIBEXECDIR}/segue)
target_compile_definitions(segue_host PRIVATE
  SEGUE_SKILL_HOST_FROM_PLUGIN_DIR="${segue_skill_host_from_plugin_dir}"
  SEGUE_SKILL_HOST_BUILD_PATH="${CMAKE_CURRENT_BINARY_DIR}/segue-skill-host")
