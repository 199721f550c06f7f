# Physics in the loop: a pick-and-place run in MuJoCo, its real-time factor (hosts/segue-sim).
if(SEGUE_BUILD_SIM)
  add_executable(bench_sim ${CMAKE_CURRENT_LIST_DIR}/bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE segue_sim_core benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(bench_sim PRIVATE SEGUE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
  segue_strict_warnings(bench_sim)
endif()
