// self_distance: for a planar robot, the smallest distance during the run between two of its links
// that share no joint (a link runs from its joint to the end of its own length); with "min", a run
// in which the arm folds onto itself fails. Links are segments: give the links' width as "min".
#include "support.hpp"

#include "segue/robot/description.hpp"
#include "segue/robot/planar_tree.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

namespace segue::task::checks {
namespace {

using Point = Eigen::Vector2d;

double point_to_segment(const Point &p, const Point &a, const Point &b) {
   const Point  ab = b - a;
   const double squared = ab.squaredNorm();
   const double t = squared > 0.0 ? std::clamp((p - a).dot(ab) / squared, 0.0, 1.0) : 0.0;
   return (p - (a + t * ab)).norm();
}

double cross(const Point &u, const Point &v) {
   return u.x() * v.y() - u.y() * v.x();
}

double segment_distance(const Point &a, const Point &b, const Point &c, const Point &d) {
   const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
   const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
   if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
      return 0.0; // they cross
   return std::min({point_to_segment(a, c, d), point_to_segment(b, c, d), point_to_segment(c, a, b),
                    point_to_segment(d, a, b)});
}

class SelfDistance final : public CheckType {
 public:
   std::shared_ptr<const robot::PlanarTree> robot;
   std::vector<std::pair<int, int>>         pairs; // links (joint indices) that share no joint

   void evaluate(const CheckInputs &in, CheckOutcome &out) const override {
      out.value = std::numeric_limits<double>::infinity();
      const auto         cache = robot->make_cache();
      const int          n = robot->dof();
      std::vector<Point> start(static_cast<std::size_t>(n)), end(static_cast<std::size_t>(n));
      Eigen::Vector2d    p;
      for (int t = 0; t < in.run.steps(); ++t) {
         robot->forward(in.run.q.row(t).transpose(), *cache);
         for (int j = 0; j < n; ++j) {
            robot->frame_position(*cache, j, p);
            end[std::size_t(j)] = p;
         }
         for (int j = 0; j < n; ++j)
            start[std::size_t(j)] = robot->parent_index(j) < 0
                                        ? Point::Zero()
                                        : end[std::size_t(robot->parent_index(j))];
         for (const auto &[i, j] : pairs)
            out.value =
                std::min(out.value, segment_distance(start[std::size_t(i)], end[std::size_t(i)],
                                                     start[std::size_t(j)], end[std::size_t(j)]));
      }
   }
};

} // namespace

std::unique_ptr<CheckType> parse_self_distance(const JsonNode &node, const Manifest &m) {
   node.allow_only({"name", "type", "max", "min"});
   auto                               c = std::make_unique<SelfDistance>();
   std::shared_ptr<robot::RobotModel> model;
   try {
      model = robot::parse_robot(m.robot, m.robot_file == m.file ? "/robot" : "",
                                 std::filesystem::path(m.robot_file).parent_path());
   } catch (const std::exception &) {
      return c; // the task's loader reports the robot's error at its own pointer
   }
   c->robot = std::dynamic_pointer_cast<const robot::PlanarTree>(model);
   if (!c->robot)
      node.at("type").fail("self_distance needs a planar robot");
   const int n = c->robot->dof();
   // Two links touch at a joint when one is the other's parent or both have the same parent.
   for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
         if (c->robot->parent_index(j) != i && c->robot->parent_index(i) != j &&
             c->robot->parent_index(i) != c->robot->parent_index(j))
            c->pairs.emplace_back(i, j);
   if (c->pairs.empty())
      node.at("type").fail("the robot has no two links that share no joint");
   return c;
}

} // namespace segue::task::checks
