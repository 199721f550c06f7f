find_package(Catch2 2 REQUIRED)
include(Catch)

# The one heap counter of the tests: malloc & co. and operator new/delete (tests/support).
add_library(segue_test_allocator OBJECT support/counting_allocator.cpp)
target_include_directories(segue_test_allocator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
segue_strict_warnings(segue_test_allocator)

# A test of a real-time path: the heap counter, plus Eigen's own check (EIGEN_RUNTIME_NO_MALLOC,
# kept on in Release by the force-included eigen_no_malloc.hpp) for support/realtime.hpp's
# RealtimeScope. Only these targets define EIGEN_RUNTIME_NO_MALLOC; the libraries are built as
# shipped.
function(segue_realtime_test target)
  target_link_libraries(${target} PRIVATE segue_test_allocator Eigen3::Eigen)
  target_compile_definitions(${target} PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(${target} PRIVATE
    "SHELL:-include ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support/eigen_no_malloc.hpp")
endfunction()
foreach(area qp host conformance learn exec robot cli task report faults skills checkpoint catalogue fuzz install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
if(SEGUE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
