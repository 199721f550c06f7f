// weight_rmse: the RMSE between the model's per-skill weights at a demonstration's phases and the
// demonstration's columns of the teacher's weights. NaN without a model (a manual run).
#include "support.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace segue::task::checks {
namespace {

class WeightRmse final : public CheckType {
 public:
   TeacherWeights teacher;

   void evaluate(const CheckInputs &in, CheckOutcome &out) const override {
      if (in.learned_weights_at_demo.empty()) { // no learned model (manual run)
         out.value = std::numeric_limits<double>::quiet_NaN();
         return;
      }
      const auto &demo = in.demonstrations.at(std::size_t(teacher.demonstration));
      const auto &learned = in.learned_weights_at_demo.at(std::size_t(teacher.demonstration));
      double      sum = 0.0;
      long        count = 0;
      for (const auto &[skill, column] : teacher.columns) {
         const int k = in.manifest.skill_index(skill), c = demo.column(column);
         for (long r = 0; r < demo.rows.rows(); ++r, ++count)
            sum += std::pow(learned(r, k) - demo.rows(r, c), 2);
      }
      out.value = count ? std::sqrt(sum / double(count)) : 0.0;
   }
   const TeacherWeights *teacher_weights() const override { return &teacher; }
};

} // namespace

std::unique_ptr<CheckType> parse_weight_rmse(const JsonNode &node, const Manifest &m) {
   node.allow_only({"name", "type", "max", "demonstration", "columns"});
   auto c = std::make_unique<WeightRmse>();
   c->teacher.demonstration = node.get_int("demonstration", 0);
   const auto columns = node.at("columns");
   columns.expect_object();
   for (auto it = columns.value().begin(); it != columns.value().end(); ++it) {
      if (m.skill_index(it.key()) < 0)
         columns.find(it.key())->fail(fmt::format("no skill named '{}'", it.key()));
      c->teacher.columns[it.key()] = columns.find(it.key())->as_string();
   }
   expect_demonstration(node, m, c->teacher.demonstration);
   return c;
}

} // namespace segue::task::checks
