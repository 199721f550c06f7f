add_executable(segue main.cpp)
target_link_libraries(segue PRIVATE segue::sdk fmt::fmt nlohmann_json::nlohmann_json)
segue_strict_warnings(segue)
