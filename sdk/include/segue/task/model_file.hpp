// Model files ("segue.model", docs/manifest.md, Outputs): a trained weight model with the
// fingerprint of the task it was trained for and the settings it was trained with.
#pragma once

#include "segue/task/task.hpp"
#include "segue/weights/weight_model.hpp"

#include <nlohmann/json.hpp>

#include <memory>
#include <string>

namespace segue::task {

// What a model's weights depend on: skill ids and plugin versions, channel bindings and sizes, the
// weight model's shape; not the robot, the goals or any other config.
nlohmann::json fingerprint(const Task &task);

// A model file's content: the task's name and fingerprint, `training` (the settings the model was
// trained with and its final loss) and the model's JSON.
nlohmann::json
model_file_json(const Task &task, nlohmann::json training, const weights::WeightModel &model);

// Writes atomically (temp file + fsync + rename).
void write_model_file(const std::string &path, const nlohmann::json &model_file);

// Reads a model file and checks its fingerprint against the task; throws InputError naming the file
// and the first difference.
std::unique_ptr<weights::WeightModel> load_model_file(const std::string &path, const Task &task);

} // namespace segue::task
