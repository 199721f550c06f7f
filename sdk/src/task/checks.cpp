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
      out.pass = std::isfinite(out.value) && (!out.bound || out.value <= *out.bound) &&
                 (!out.min_bound || out.value >= *out.min_bound);
      outcomes.push_back(out);
   }
   return outcomes;
}

} // namespace segue::task
