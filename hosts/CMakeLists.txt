add_subdirectory(segue)
if(SEGUE_BUILD_SIM)
  add_subdirectory(segue-sim)
endif()
