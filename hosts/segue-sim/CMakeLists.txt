# segue-sim: the task run with physics in the loop (MuJoCo; docs/simulation.md). Optional:
# SEGUE_BUILD_SIM (ON when MuJoCo is found). It shares the `segue` command's argument parser, task
# loading and process guards (hosts/segue) by compiling them in.
set(cli ${CMAKE_CURRENT_SOURCE_DIR}/../segue)
add_library(segue_sim_core STATIC mjcf.cpp simulator.cpp render.cpp)
target_include_directories(segue_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(urdfdom REQUIRED CONFIG)
# The frames (render.cpp): a hidden GLFW window for MuJoCo's OpenGL context (Debian: libglfw3-dev),
# PNG files deflated by zlib (zlib1g-dev).
find_package(glfw3 REQUIRED CONFIG)
find_package(ZLIB REQUIRED)
target_link_libraries(segue_sim_core PUBLIC segue::sdk mujoco::mujoco fmt::fmt nlohmann_json::nlohmann_json
                      PRIVATE urdfdom::urdfdom_model glfw ZLIB::ZLIB)
segue_strict_warnings(segue_sim_core)

add_executable(segue-sim main.cpp ${cli}/arguments.cpp ${cli}/exit_codes.cpp ${cli}/process_guard.cpp
               ${cli}/task_cli.cpp)
target_link_libraries(segue-sim PRIVATE segue_sim_core)
segue_strict_warnings(segue-sim)
