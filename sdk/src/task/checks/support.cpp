// What the check types' units share (support.hpp).
#include "support.hpp"

#include "../manifest_refs.hpp"
#include "segue/geometry/manifold.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace segue::task::checks {

std::string quantity_of(const JsonNode &node, const char *key, const Manifest &m) {
   const auto q = node.at(key);
   expect_quantity(q, m.quantities);
   return q.as_string();
}

std::vector<double>
values_for(const JsonNode &node, const char *key, const Manifest &m, const std::string &quantity) {
   const auto values = node.at(key);
   auto       v = values.as_numbers();
   const int  dim = find_quantity(m.quantities, quantity)->spec.dim;
   if (int(v.size()) != dim)
      values.fail(fmt::format("expected {} values for quantity '{}'", dim, quantity));
   return v;
}

bool in_degrees(const JsonNode &node) {
   const auto unit = node.get_string("unit", std::string("native"));
   if (unit != "native" && unit != "deg")
      node.at("unit").fail("expected 'native' or 'deg'");
   return unit == "deg";
}

std::vector<std::string> skill_names(const JsonNode &node, const Manifest &m) {
   auto names = node.as_strings();
   if (names.size() < 2)
      node.fail("expected at least 2 skill names");
   for (std::size_t i = 0; i < names.size(); ++i)
      if (m.skill_index(names[i]) < 0)
         node[i].fail(fmt::format("no skill named '{}'", names[i]));
   return names;
}

void expect_step(const JsonNode &node, int step) {
   if (step < -1)
      node.at("step").fail("expected a step index >= 0");
}

void expect_demonstration(const JsonNode &node, const Manifest &m, int demonstration) {
   const int n = m.training ? int(m.training->demonstrations.size()) : 0;
   if (demonstration < 0 || demonstration >= n)
      node.fail(fmt::format("demonstration {} does not exist ({} in /training/demonstrations)",
                            demonstration, n));
}

std::vector<int> skill_indices(const Manifest &m, const std::vector<std::string> &names) {
   std::vector<int> k;
   for (const auto &name : names)
      k.push_back(m.skill_index(name));
   return k;
}

Eigen::VectorXd as_vector(const std::vector<double> &v) {
   return Eigen::Map<const Eigen::VectorXd>(v.data(), long(v.size()));
}

int step_looked_at(int step, const RunRecord &run) {
   return step >= 0 ? step : run.steps() - 1;
}

double
distance_at(const Manifest &m, const RunRecord &run, int qi, int step, const Eigen::VectorXd &p) {
   const auto           &spec = m.quantities[std::size_t(qi)].spec;
   const Eigen::VectorXd x = run.quantities[std::size_t(qi)].row(step).transpose();
   return segue::distance(spec.geometry, x, p);
}

double max_deviation(const RunRecord &run, int qi, int step, const Eigen::VectorXd &target) {
   return (run.quantities[std::size_t(qi)].row(step).transpose() - target).cwiseAbs().maxCoeff();
}

} // namespace segue::task::checks
