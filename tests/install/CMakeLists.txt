# The installed SDK, moved to another prefix, with the build tree gone (label "install"): `segue`
# finds its own plugins and children, and an out-of-tree program builds and runs against it.
add_test(NAME "install: relocated prefix without the build tree"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/relocated_install.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties("install: relocated prefix without the build tree" PROPERTIES
  LABELS "install" SKIP_RETURN_CODE 77 TIMEOUT 900)

# samples/c_plugin against the ABI-only package: find_package(segue COMPONENTS abi) with every
# dependency of the SDK disabled, and pkg-config segue-abi; both pass `segue check-plugin`.
add_test(NAME "install: plain-C plugin against the ABI-only package"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/c_plugin.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties("install: plain-C plugin against the ABI-only package" PROPERTIES
  LABELS "install" TIMEOUT 900)
