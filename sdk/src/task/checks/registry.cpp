// The table of check types: the one list of the types a manifest's "checks" may name. Each type is
// one unit, checks/<type>.cpp, defining its parser; its row here makes it known (a new type: the
// unit, its declaration and row here, its test, its row in docs/manifest.md and
// its branch in docs/manifest.schema.json; tests/task/test_check_table.cpp checks that they agree).
// The rows are in the order the unknown-type error lists them.
#include "support.hpp"

namespace segue::task {
namespace checks {

// Each type's parser, defined in its unit (a definition that does not match Parser is an undefined
// reference to it at link time).
Parser parse_min_distance, parse_final_distance, parse_final_within, parse_grasp_window,
    parse_weight_rmse, parse_path_rmse, parse_tilt_duration, parse_mean_squared_jerk,
    parse_velocity_dips, parse_transitions, parse_joint_limit_margin, parse_self_distance;

} // namespace checks

namespace {

const CheckTypeEntry table[] = {
    {"min_distance", checks::parse_min_distance},
    {"final_distance", checks::parse_final_distance},
    {"final_within", checks::parse_final_within},
    {"grasp_window", checks::parse_grasp_window},
    {"weight_rmse", checks::parse_weight_rmse},
    {"path_rmse", checks::parse_path_rmse},
    {"tilt_duration", checks::parse_tilt_duration},
    {"mean_squared_jerk", checks::parse_mean_squared_jerk},
    {"velocity_dips", checks::parse_velocity_dips},
    {"transitions", checks::parse_transitions},
    {"joint_limit_margin", checks::parse_joint_limit_margin},
    {"self_distance", checks::parse_self_distance},
};

} // namespace

std::span<const CheckTypeEntry> check_types() {
   return table;
}

} // namespace segue::task
