// Task checks: what every check type shares (the common fields, the type looked up in the table,
// the pass rule); the types themselves are the units of checks/.
#include "segue/task/checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace segue::task {
namespace {

// "a, b or c"
std::string type_names() {
   const auto  types = check_types();
   std::string list;
   for (std::size_t i = 0; i < types.size(); ++i)
      list +=
          fmt::format("{}{}", i == 0 ? "" : (i + 1 == types.size() ? " or " : ", "), types[i].name);
   return list;
}

// Why a check compared with demonstration `d` does not apply to a run of `m` (empty: it does):
// the first variable whose value in the run differs from the demonstration's set-up, i.e. the
// declared values overridden by the demonstration's own variables.
std::string other_setup(const Manifest &m, int d) {
   if (!m.training || d < 0 || d >= int(m.training->demonstrations.size()))
      return {};
   Variables setup = m.declared_variables;
   for (const auto &[name, value] : m.training->demonstrations[std::size_t(d)].variables)
      setup[name] = value;
   for (const auto &[name, value] : m.variables) {
      const auto there = setup.find(name);
      if (there == setup.end() || there->second != value)
         return fmt::format("the run's set-up is not demonstration {}'s (variable '{}' is {} here, "
                            "{} there)",
                            d, name, value.dump(),
                            there == setup.end() ? "undefined" : there->second.dump());
   }
   return {};
}

} // namespace

Check parse_check(const JsonNode &node, const Manifest &manifest) {
   Check c;
   c.pointer = node.pointer();
   c.name = node.get_string("name");
   c.type = node.get_string("type");
   if (auto max = node.find("max"))
      c.max = max->as_number();
   if (auto min = node.find("min"))
      c.min = min->as_number();
   const auto types = check_types();
   const auto type = std::find_if(types.begin(), types.end(),
                                  [&](const CheckTypeEntry &t) { return t.name == c.type; });
   if (type == types.end())
      node.at("type").fail(
          fmt::format("unknown check type '{}' (expected {})", c.type, type_names()));
   c.parameters = type->parse(node, manifest);
   return c;
}

std::vector<CheckOutcome>
evaluate_checks(const Manifest                     &manifest,
                const RunRecord                    &run,
                const std::vector<CsvTable>        &demonstrations,
                const std::vector<Eigen::MatrixXd> &learned_weights_at_demo) {
   const CheckInputs         in{manifest, run, demonstrations, learned_weights_at_demo};
   std::vector<CheckOutcome> outcomes;
   for (const auto &check : manifest.checks) {
      if (!check.parameters)
         throw std::invalid_argument(
             fmt::format("{}: {}: check '{}' has no parameters (make checks with parse_check)",
                         manifest.file, check.pointer, check.name));
      CheckOutcome out{check.name, 0.0, check.max, true};
      if (run.steps() == 0) // the run stopped before its first step
         out.value = std::numeric_limits<double>::quiet_NaN();
      else
         check.parameters->evaluate(in, out);
      out.min_bound = check.min;
      out.skipped = other_setup(manifest, check.parameters->compared_demonstration());
      out.pass = !out.skipped.empty() ||
                 (std::isfinite(out.value) && (!out.bound || out.value <= *out.bound) &&
                  (!out.min_bound || out.value >= *out.min_bound));
      outcomes.push_back(out);
   }
   return outcomes;
}

} // namespace segue::task
