find_package(Catch2 2 REQUIRED)
include(Catch)

# The one heap counter of the tests: malloc & co. and operator new/delete (tests/support).
add_library(segue_test_allocator OBJECT support/counting_allocator.cpp)
target_include_directories(segue_test_allocator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
segue_strict_warnings(segue_test_allocator)

# A test of a real-time path: the heap counter (malloc & co. and operator new, so Eigen's
# allocations too) for support/realtime.hpp's RealtimeScope. RealtimeScope also turns Eigen's own
# check off-limits (EIGEN_RUNTIME_NO_MALLOC, defined for the whole build: CMakeLists.txt): where
# assertions are compiled in (the ASan job's build), an Eigen allocation aborts at its line.
function(segue_realtime_test target)
  target_link_libraries(${target} PRIVATE segue_test_allocator Eigen3::Eigen)
endfunction()
foreach(area qp host conformance learn exec robot cli task demo report faults rogue skills checkpoint files catalogue randtasks fuzz install docs python sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
if(SEGUE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
