// What the check types' units share: reading the keys several types have, and looking at a run.
#pragma once

#include "segue/task/checks.hpp"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace segue::task::checks {

// The signature of every type's parser (checks/<type>.cpp), as registry.cpp's table holds it.
using Parser = std::unique_ptr<CheckType>(const JsonNode &node, const Manifest &manifest);

// ---- reading -----------------------------------------------------------------------------------

// The member `key`: the name of a declared quantity.
std::string quantity_of(const JsonNode &node, const char *key, const Manifest &m);

// The member `key`: as many numbers as the quantity has dimensions.
std::vector<double>
values_for(const JsonNode &node, const char *key, const Manifest &m, const std::string &quantity);

// "unit": "native" (the default) or "deg"; true for degrees.
bool in_degrees(const JsonNode &node);

// At least two names of the manifest's skills.
std::vector<std::string> skill_names(const JsonNode &node, const Manifest &m);

// "step" (read with the default -1: the last step) is -1 or a step index.
void expect_step(const JsonNode &node, int step);

// A training demonstration of that index exists.
void expect_demonstration(const JsonNode &node, const Manifest &m, int demonstration);

// ---- evaluating --------------------------------------------------------------------------------

// Indices of the named skills (the parser checked that they exist).
std::vector<int> skill_indices(const Manifest &m, const std::vector<std::string> &names);

Eigen::VectorXd as_vector(const std::vector<double> &v);

// The step a check that looks at one step looks at: `step`, or the last one for -1.
int step_looked_at(int step, const RunRecord &run);

// Distance (geodesic on unit geometries) of quantity `qi` at `step` to `p`.
double
distance_at(const Manifest &m, const RunRecord &run, int qi, int step, const Eigen::VectorXd &p);

// The largest absolute coordinate difference of quantity `qi` at `step` from `target`.
double max_deviation(const RunRecord &run, int qi, int step, const Eigen::VectorXd &target);

} // namespace segue::task::checks
