# The SDK: the C ABI (header-only) and the host-side C++ libraries, one per folder of src/, in data-flow
# order. Each library may depend only on the ones above it.
add_library(segue_abi INTERFACE)
add_library(segue::abi ALIAS segue_abi)
target_include_directories(segue_abi INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

foreach(module files qp geometry compose robot host conformance weights train exec task report)
  add_subdirectory(src/${module})
endforeach()

add_library(segue_sdk INTERFACE)
add_library(segue::sdk ALIAS segue_sdk)
target_link_libraries(segue_sdk INTERFACE segue::files segue::qp segue::geometry segue::compose segue::robot segue::host
                      segue::conformance
                      segue::weights segue::train segue::exec segue::task segue::report)
