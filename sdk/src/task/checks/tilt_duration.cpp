// tilt_duration: the longest time [s] the angle between a frame's axis (rotated into the world) and
// a world direction stays at or above a threshold: how long the bottle pours.
#include "support.hpp"

#include "../manifest_refs.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace segue::task::checks {
namespace {

class TiltDuration final : public CheckType {
 public:
   std::string         quantity_name;   // a unit quaternion
   std::vector<double> axis;            // the frame's axis (in its own coordinates)
   std::vector<double> reference;       // the world direction the tilt is measured from
   double              threshold = 0.0; // [deg]

   void evaluate(const CheckInputs &in, CheckOutcome &out) const override {
      const auto           &run = in.run;
      const int             qi = in.manifest.quantity_index(quantity_name);
      const Eigen::Vector3d a = Eigen::Vector3d(axis.data()).normalized();
      const Eigen::Vector3d r = Eigen::Vector3d(reference.data()).normalized();
      const double          limit = threshold * std::numbers::pi / 180.0;
      int                   longest = 0, current = 0;
      for (int t = 0; t < run.steps(); ++t) {
         const auto              &row = run.quantities[std::size_t(qi)].row(t);
         const Eigen::Quaterniond q(row[0], row[1], row[2], row[3]);
         const double             c = std::clamp((q.normalized() * a).dot(r), -1.0, 1.0);
         current = std::acos(c) >= limit ? current + 1 : 0;
         longest = std::max(longest, current);
      }
      out.value = longest * run.dt;
   }
   std::string quantity() const override { return quantity_name; }
};

} // namespace

std::unique_ptr<CheckType> parse_tilt_duration(const JsonNode &node, const Manifest &m) {
   node.allow_only({"name", "type", "max", "min", "quantity", "axis", "reference", "threshold"});
   auto c = std::make_unique<TiltDuration>();
   c->quantity_name = quantity_of(node, "quantity", m);
   if (find_quantity(m.quantities, c->quantity_name)->spec.geometry != Geometry::unit_quaternion)
      node.at("quantity").fail("tilt_duration needs a unit_quaternion quantity");
   const auto direction = [&](const char *key) {
      auto v = node.find(key) ? node.at(key).as_numbers() : std::vector<double>{0.0, 0.0, 1.0};
      if (v.size() != 3 || Eigen::Vector3d(v.data()).norm() < 1e-9)
         node.at(key).fail("expected a non-zero 3-D direction");
      return v;
   };
   c->axis = direction("axis");
   c->reference = direction("reference");
   c->threshold = node.get_number("threshold");
   if (c->threshold <= 0.0 || c->threshold >= 180.0)
      node.at("threshold").fail("expected an angle in (0, 180) degrees");
   return c;
}

} // namespace segue::task::checks
