// Robot descriptions and quantity bindings read from JSON (format: docs/execution.md).
//
// Errors throw ModelError with a message that starts with the JSON pointer of the value at fault,
// e.g.
// "/robot/joints/3/length: expected a positive number"; `pointer` is where `json` sits in its
// document.
#pragma once

#include "segue/robot/model.hpp"
#include "segue/robot/task_map.hpp"

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <memory>
#include <string>

namespace segue::robot {

// {"type": "planar", "joints": [...], "frames": {...}, "limits": ..., "velocity_limit": ...} or
// {"type": "urdf", "file": ..., "base": ..., "tip": ... | "chains": [...], ...}. A relative URDF
// "file" is resolved against `base_folder` (the folder of the file `json` came from); empty: the
// working directory.
std::shared_ptr<RobotModel> parse_robot(const nlohmann::json        &json,
                                        const std::string           &pointer = "",
                                        const std::filesystem::path &base_folder = {});

// {"position": "wrist"} | {"orientation": "wrist"} | {"joints": ["lf0", "lf1"]}
QuantityBinding parse_binding(const nlohmann::json &json, const std::string &pointer = "");

} // namespace segue::robot
