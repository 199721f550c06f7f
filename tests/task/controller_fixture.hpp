// The pick-and-place sample's teacher and a model trained for it, for the Controller tests.
#pragma once

#include <segue/task/pipeline.hpp>

#include <string>

namespace segue::task::test {

inline const std::string teacher_manifest =
    SEGUE_SOURCE_DIR "/samples/pick_and_place/teacher_diagonal.json";

// Trains the manifest's model with its own settings (the sample: 0.6 s) into `path`.
inline void train_model(const std::string &manifest, const std::string &path) {
   auto       task = load_task(manifest);
   const auto data = build_dataset(task);
   write_model_file(path, train_task(task, data).model_file);
}

} // namespace segue::task::test
