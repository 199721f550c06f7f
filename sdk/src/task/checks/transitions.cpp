// transitions: the largest error of the hand-over phases, max over k of |ŝ_k − s_k|, ŝ_k the first
// phase, after the previous hand-over, at which skill k + 1's weight reaches skill k's. NaN when a
// hand-over never happens.
#include "support.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace segue::task::checks {
namespace {

class Transitions final : public CheckType {
 public:
   std::vector<std::string> skills;   // in their order of activation
   std::vector<double>      expected; // the phases of the expected hand-overs

   void evaluate(const CheckInputs &in, CheckOutcome &out) const override {
      out.value = error(in.manifest, in.run);
   }

 private:
   double error(const Manifest &m, const RunRecord &run) const {
      const auto k = skill_indices(m, skills);
      double     worst = 0.0;
      int        t = 0;
      for (std::size_t i = 0; i + 1 < k.size(); ++i) {
         while (t < run.steps() && run.skill_weights(t, k[i + 1]) < run.skill_weights(t, k[i]))
            ++t;
         if (t == run.steps())
            return std::numeric_limits<double>::quiet_NaN();
         worst = std::max(worst, std::abs(run.phase[t] - expected[i]));
         ++t; // the next hand-over comes after this one
      }
      return worst;
   }
};

} // namespace

std::unique_ptr<CheckType> parse_transitions(const JsonNode &node, const Manifest &m) {
   node.allow_only({"name", "type", "max", "min", "skills", "expected"});
   auto c = std::make_unique<Transitions>();
   c->skills = skill_names(node.at("skills"), m);
   c->expected = node.at("expected").as_numbers();
   if (c->expected.size() + 1 != c->skills.size())
      node.at("expected")
          .fail(fmt::format("expected {} phases (one per hand-over)", c->skills.size() - 1));
   return c;
}

} // namespace segue::task::checks
