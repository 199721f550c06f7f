#include "segue/weights/weight_model.hpp"

#include "segue/weights/diagonal_weights.hpp"
#include "segue/weights/full_weights.hpp"
#include "segue/weights/phase_table_weights.hpp"

#include "json_checks.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <stdexcept>

namespace segue::weights {

const char *to_string(WeightType type) noexcept {
   switch (type) {
   case WeightType::diagonal:
      return "diagonal";
   case WeightType::full:
      return "full";
   case WeightType::phase_table:
      return "phase_table";
   }
   return "diagonal";
}

std::optional<WeightType> weight_type_from_string(std::string_view name) noexcept {
   for (const auto type : {WeightType::diagonal, WeightType::full, WeightType::phase_table})
      if (name == to_string(type))
         return type;
   if (name == "baseline") // manifests written before the per-phase fit had one name
      return WeightType::phase_table;
   return std::nullopt;
}

SkillBlocks SkillBlocks::from_layout(const BlendLayout &layout) {
   SkillBlocks blocks;
   int         z = 0;
   for (const auto &skill : layout.skills) {
      if (skill.z_offset != z)
         throw std::invalid_argument(fmt::format(
             "skill '{}': z blocks must be contiguous in skill order (offset {}, expected {})",
             skill.name, skill.z_offset, z));
      blocks.names.push_back(skill.name);
      blocks.z_offset.push_back(skill.z_offset);
      blocks.z_dim.push_back(skill.z_dim);
      blocks.group.push_back(skill.group);
      z += skill.z_dim;
   }
   blocks.groups = layout.groups;
   blocks.n_z = layout.n_z;
   if (z != layout.n_z)
      throw std::invalid_argument(
          fmt::format("layout: skill blocks cover {} of n_z = {} entries", z, layout.n_z));
   return blocks;
}

void WeightModel::evaluate(double s, Eigen::Ref<Eigen::MatrixXd> W, Workspace &ws) const noexcept {
   const double phase[1] = {s};
   ws.factored = false;
   forward_batch(phase, ws);
   if (is_diagonal()) {
      W.setZero();
      W.diagonal() = ws.w_diag.col(0);
   } else {
      W = ws.W[0];
   }
}

void WeightModel::batch_multiply(Workspace                               &ws,
                                 int                                      b,
                                 const Eigen::Ref<const Eigen::VectorXd> &x,
                                 Eigen::Ref<Eigen::VectorXd>              y) const noexcept {
   if (is_diagonal())
      y = ws.w_diag.col(b).cwiseProduct(x);
   else
      y.noalias() = ws.W[b] * x;
}

void WeightModel::skill_weights(double                      s,
                                Eigen::Ref<Eigen::VectorXd> w,
                                Workspace                  &ws) const noexcept {
   const double phase[1] = {s};
   forward_batch(phase, ws);
   batch_skill_weights(ws, 0, w);
}

void WeightModel::gradient(double                                   s,
                           const Eigen::Ref<const Eigen::MatrixXd> &dL_dW,
                           Eigen::Ref<Eigen::VectorXd>              grad,
                           Workspace                               &ws) const noexcept {
   const double phase[1] = {s};
   ws.factored = false;
   forward_batch(phase, ws);
   if (is_diagonal())
      ws.dw_diag.col(0) = dL_dW.diagonal();
   else
      ws.dW[0] = dL_dW;
   backward_batch(ws, grad);
}

nlohmann::json WeightModel::json_header() const {
   nlohmann::json skills = nlohmann::json::array();
   for (int k = 0; k < n_skills(); ++k)
      skills.push_back(
          {{"name", blocks_.names[k]}, {"z_dim", blocks_.z_dim[k]}, {"group", blocks_.group[k]}});
   return {{"format", "segue.weights"}, {"version", 1}, {"type", type()}, {"skills", skills}};
}

namespace {

void check_header(const nlohmann::json &json, const SkillBlocks &blocks) {
   if (!json.is_object() || json.value("format", "") != "segue.weights")
      throw std::invalid_argument(
          "/format: not a Segue weight model; expected \"format\": \"segue.weights\"");
   if (!json.contains("version") || !json["version"].is_number_integer() ||
       json["version"].get<int>() != 1)
      throw std::invalid_argument(
          "/version: unsupported weight-model version; this build reads version 1");
   if (!json.contains("skills") || !json["skills"].is_array())
      throw std::invalid_argument("/skills: missing; expected the list of skills the model was "
                                  "trained for");
   const auto &skills = json["skills"];
   if (int(skills.size()) != blocks.n_skills())
      throw std::invalid_argument(
          fmt::format("/skills: the model has {} skills, the task has {}; retrain for this task",
                      skills.size(), blocks.n_skills()));
   for (int k = 0; k < blocks.n_skills(); ++k) {
      const auto &s = skills[k];
      if (!s.is_object())
         throw std::invalid_argument(fmt::format(
             "/skills/{}: expected {{\"name\": ..., \"z_dim\": ..., \"group\": ...}}", k));
      detail::require_only_keys(s, {"name", "z_dim", "group"}, fmt::format("/skills/{}", k));
      const auto name = s.value("name", std::string());
      if (name != blocks.names[k])
         throw std::invalid_argument(fmt::format(
             "/skills/{}/name: model skill '{}' where the task has '{}'; retrain or reorder", k,
             name, blocks.names[k]));
      if (s.value("z_dim", -1) != blocks.z_dim[k])
         throw std::invalid_argument(
             fmt::format("/skills/{}/z_dim: {} in the model, {} in the task for skill '{}'", k,
                         s.value("z_dim", -1), blocks.z_dim[k], name));
      if (s.value("group", -1) != blocks.group[k])
         throw std::invalid_argument(
             fmt::format("/skills/{}/group: {} in the model, {} in the task for skill '{}'", k,
                         s.value("group", -1), blocks.group[k], name));
   }
}

DiagonalWeights
diagonal_from(const nlohmann::json &json, const SkillBlocks &blocks, const std::string &where) {
   if (!json.contains("network"))
      throw std::invalid_argument(fmt::format("{}/network: missing", where));
   const double logit_floor =
       json.contains("logit_floor")
           ? detail::bounded_number(json["logit_floor"], detail::max_parameter,
                                    where + "/logit_floor")
           : -30.0;
   return DiagonalWeights(blocks, Mlp::from_json(json["network"], where + "/network"), logit_floor);
}

// A full model: both networks, and the coupling its file names (absent in files older than the
// option: every skill pair coupled).
std::unique_ptr<WeightModel> full_from(const nlohmann::json &json, const SkillBlocks &blocks) {
   if (!json.contains("diagonal") || !json.contains("offdiag"))
      throw std::invalid_argument("/diagonal, /offdiag: a full model needs both networks");
   const auto        field = json.find("coupling");
   const std::string coupling = field == json.end()  ? to_string(Coupling::all)
                                : field->is_string() ? field->get<std::string>()
                                                     : field->dump();
   const auto        parsed = coupling_from_string(coupling);
   if (!parsed)
      throw std::invalid_argument(fmt::format("/coupling: '{}'; expected \"{}\" or \"{}\"",
                                              coupling, to_string(Coupling::all),
                                              to_string(Coupling::groups)));
   if (!json["diagonal"].is_object())
      throw std::invalid_argument("/diagonal: expected {\"logit_floor\": ..., \"network\": ...}");
   detail::require_only_keys(json["diagonal"], {"logit_floor", "network"}, "/diagonal");
   const double v_max =
       json.contains("v_max") ? detail::bounded_number(json["v_max"], 1.0, "/v_max") : 0.9;
   return std::make_unique<FullWeights>(Mlp::from_json(json["offdiag"], "/offdiag"),
                                        diagonal_from(json["diagonal"], blocks, "/diagonal"), v_max,
                                        *parsed);
}

} // namespace

std::unique_ptr<WeightModel> weight_model_from_json(const nlohmann::json &json,
                                                    const BlendLayout    &layout) {
   const SkillBlocks blocks = SkillBlocks::from_layout(layout);
   check_header(json, blocks);
   const std::string type = json.value("type", "");
   // A model file names its type as the writers do (WeightModel::type(), to_string): the older
   // manifest spelling "baseline" was never written to a model file, so it is refused here.
   if (const auto parsed = weight_type_from_string(type); parsed && type == to_string(*parsed)) {
      switch (*parsed) {
      case WeightType::diagonal:
         detail::require_only_keys(
             json, {"format", "version", "type", "skills", "logit_floor", "network"}, "");
         return std::make_unique<DiagonalWeights>(diagonal_from(json, blocks, ""));
      case WeightType::full:
         detail::require_only_keys(
             json,
             {"format", "version", "type", "skills", "v_max", "coupling", "diagonal", "offdiag"},
             "");
         return full_from(json, blocks);
      case WeightType::phase_table:
         detail::require_only_keys(
             json, {"format", "version", "type", "skills", "phases", "weights"}, "");
         return std::make_unique<PhaseTableWeights>(PhaseTableWeights::from_json(json, blocks));
      }
   }
   throw std::invalid_argument(
       fmt::format("/type: unknown weight model '{}'; expected \"{}\", \"{}\" or \"{}\"", type,
                   to_string(WeightType::diagonal), to_string(WeightType::full),
                   to_string(WeightType::phase_table)));
}

} // namespace segue::weights
