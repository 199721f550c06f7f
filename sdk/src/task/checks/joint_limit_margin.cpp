// joint_limit_margin: the closest any joint (or each of the named joints) comes to one of its
// position limits during the run; with "min", a run that ends on (or near) a limit fails.
#include "support.hpp"

#include "segue/robot/description.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

namespace segue::task::checks {
namespace {

class JointLimitMargin final : public CheckType {
 public:
   struct Joint {
      int    index; // column of the run's q
      double lower, upper;
   };
   std::vector<Joint> joints; // those with finite limits
   bool               degrees = false;

   void evaluate(const CheckInputs &in, CheckOutcome &out) const override {
      out.value = joints.empty() ? std::numeric_limits<double>::quiet_NaN()
                                 : std::numeric_limits<double>::infinity();
      for (int t = 0; t < in.run.steps(); ++t)
         for (const auto &j : joints) {
            const double q = in.run.q(t, j.index);
            out.value = std::min({out.value, q - j.lower, j.upper - q});
         }
      if (degrees)
         out.value *= 180.0 / std::numbers::pi;
   }
};

// The robot of the manifest, or null when its description is not valid: the task's loader
// reports that, at the robot's own pointer.
std::shared_ptr<robot::RobotModel> robot_of(const Manifest &m) {
   try {
      return robot::parse_robot(m.robot, m.robot_file == m.file ? "/robot" : "",
                                std::filesystem::path(m.robot_file).parent_path());
   } catch (const std::exception &) {
      return nullptr;
   }
}

} // namespace

std::unique_ptr<CheckType> parse_joint_limit_margin(const JsonNode &node, const Manifest &m) {
   node.allow_only({"name", "type", "max", "min", "joints", "unit"});
   auto c = std::make_unique<JointLimitMargin>();
   c->degrees = in_degrees(node);
   const auto robot = robot_of(m);
   if (!robot)
      return c;
   const auto              &names = robot->joint_names();
   std::vector<std::string> wanted = names;
   if (const auto joints = node.find("joints")) {
      wanted = joints->as_strings();
      if (wanted.empty())
         joints->fail("expected at least one joint name");
      for (std::size_t i = 0; i < wanted.size(); ++i)
         if (std::find(names.begin(), names.end(), wanted[i]) == names.end())
            (*joints)[i].fail(fmt::format("no joint '{}' (the robot's joints: {})", wanted[i],
                                          fmt::join(names, ", ")));
   }
   for (const auto &name : wanted) {
      const int   j = int(std::find(names.begin(), names.end(), name) - names.begin());
      const auto &limits = robot->limits()[std::size_t(j)];
      if (std::isfinite(limits.lower) && std::isfinite(limits.upper))
         c->joints.push_back({j, limits.lower, limits.upper});
   }
   if (c->joints.empty())
      node.fail("none of the joints it looks at has finite position limits");
   return c;
}

} // namespace segue::task::checks
