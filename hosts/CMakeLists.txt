add_subdirectory(segue)
