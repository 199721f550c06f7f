// Model files: the fingerprint of what a model's weights depend on, written and checked side by
// side, and the file's content.
#include "segue/task/model_file.hpp"

#include "json_difference.hpp"

#include "segue/task/csv_table.hpp"
#include "segue/task/errors.hpp"
#include "segue/task/json_reader.hpp"

#include <fmt/format.h>

namespace segue::task {
namespace {

// The weight type as fingerprints name it: as manifests did when the first model files were
// written ("baseline" for phase_table), so that those files stay valid for either spelling.
const char *fingerprint_name(weights::WeightType type) {
   return type == weights::WeightType::phase_table ? "baseline" : weights::to_string(type);
}

nlohmann::json fingerprint_weights(const WeightsEntry &w) {
   nlohmann::json f = {{"type", fingerprint_name(w.type)},
                       {"hidden", w.hidden},
                       {"activation", weights::activation_name(w.activation)}};
   if (w.type == weights::WeightType::full) {
      f["max_correlation"] = w.max_correlation;
      if (w.coupling != weights::Coupling::all) // older fingerprints unchanged
         f["coupling"] = weights::to_string(w.coupling);
   }
   return f;
}

} // namespace

nlohmann::json fingerprint(const Task &task) {
   nlohmann::json f;
   f["quantities"] = nlohmann::json::array();
   for (const auto &q : task.layout.quantities)
      f["quantities"].push_back(
          {{"name", q.name}, {"geometry", to_string(q.geometry)}, {"dim", q.dim}});
   f["skills"] = nlohmann::json::array();
   for (std::size_t k = 0; k < task.layout.skills.size(); ++k) {
      const auto    &skill = task.layout.skills[k];
      const auto    &info = task.skills[k]->info();
      nlohmann::json channels = nlohmann::json::array();
      for (int c : skill.channels) {
         const auto &ch = task.layout.channels[std::size_t(c)];
         channels.push_back({{"quantity", task.layout.quantities[std::size_t(ch.quantity)].name},
                             {"level", ch.level == Level::target ? "target" : "velocity"},
                             {"tangent_dim", ch.tangent_dim}});
      }
      f["skills"].push_back({{"name", skill.name},
                             {"plugin", info.id},
                             {"plugin_version", info.version},
                             {"group", skill.group},
                             {"channels", channels}});
   }
   f["weights"] = fingerprint_weights(task.manifest.weights);
   return f;
}

std::string first_difference(const nlohmann::json &a,
                             const nlohmann::json &b,
                             const std::string    &at,
                             const char           *holder) {
   const bool both_numbers = a.is_number() && b.is_number(); // 6 and 6u are the same dimension
   if ((a.type() != b.type() && !both_numbers) || (!a.is_structured() && a != b))
      return fmt::format("{}: {} has {}, this task has {}", at.empty() ? "/" : at, holder, a.dump(),
                         b.dump());
   if (a.is_object()) {
      // Keys both sides have first: a different weight type says more than a key it implies.
      for (auto it = a.begin(); it != a.end(); ++it) {
         if (!b.contains(it.key()))
            continue;
         auto d = first_difference(*it, b.at(it.key()), at + "/" + it.key(), holder);
         if (!d.empty())
            return d;
      }
      for (auto it = a.begin(); it != a.end(); ++it)
         if (!b.contains(it.key()))
            return fmt::format("{}/{}: {} has {}, this task has nothing", at, it.key(), holder,
                               it->dump());
      for (auto it = b.begin(); it != b.end(); ++it)
         if (!a.contains(it.key()))
            return fmt::format("{}/{}: {} has nothing, this task has {}", at, it.key(), holder,
                               it->dump());
   } else if (a.is_array()) {
      if (a.size() != b.size())
         return fmt::format("{}: {} has {} entries, this task has {}", at.empty() ? "/" : at,
                            holder, a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) {
         auto d = first_difference(a[i], b[i], fmt::format("{}/{}", at, i), holder);
         if (!d.empty())
            return d;
      }
   }
   return {};
}

nlohmann::json
model_file_json(const Task &task, nlohmann::json training, const weights::WeightModel &model) {
   // No timings in the file: the same seed gives a byte-identical model.
   nlohmann::json file;
   file["format"] = "segue.model";
   file["version"] = 1;
   file["task"] = task.manifest.name;
   file["fingerprint"] = fingerprint(task);
   file["training"] = std::move(training);
   file["weights"] = model.to_json();
   return file;
}

void write_model_file(const std::string &path, const nlohmann::json &model_file) {
   write_file_atomically(path, json_text(model_file, 1) + "\n");
}

std::unique_ptr<weights::WeightModel> load_model_file(const std::string &path, const Task &task) {
   const nlohmann::json file = read_json_file(path);
   const JsonNode       root(file, path);
   if (root.get_string("format", std::string()) != "segue.model")
      root.fail("not a Segue model file (expected \"format\": \"segue.model\")");
   root.allow_only({"format", "version", "task", "fingerprint", "training", "weights"});
   if (root.get_int("version", 0) != 1)
      root.at("version").fail("this segue reads model files of version 1");
   const auto difference =
       first_difference(root.at("fingerprint").value(), fingerprint(task), "/fingerprint");
   if (!difference.empty())
      throw InputError(fmt::format("{}: made for another task: {} (retrain with `segue train {}`)",
                                   path, difference, task.manifest.file));
   try {
      return weights::weight_model_from_json(root.at("weights").value(), task.layout);
   } catch (const std::exception &e) {
      throw InputError(fmt::format("{}: /weights: {}", path, e.what()));
   }
}

} // namespace segue::task
