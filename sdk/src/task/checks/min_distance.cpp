// min_distance: the closest the run comes to a point, over every step (geodesic on unit
// geometries; "unit": "deg" reports degrees).
#include "support.hpp"

#include <algorithm>
#include <limits>
#include <numbers>

namespace segue::task::checks {
namespace {

class MinDistance final : public CheckType {
 public:
   std::string         quantity_name;
   std::vector<double> point;
   bool                degrees = false;

   void evaluate(const CheckInputs &in, CheckOutcome &out) const override {
      const int             qi = in.manifest.quantity_index(quantity_name);
      const Eigen::VectorXd p = as_vector(point);
      out.value = std::numeric_limits<double>::infinity();
      for (int t = 0; t < in.run.steps(); ++t)
         out.value = std::min(out.value, distance_at(in.manifest, in.run, qi, t, p));
      if (degrees)
         out.value *= 180.0 / std::numbers::pi;
   }
   std::string             quantity() const override { return quantity_name; }
   std::vector<CheckPoint> points() const override { return {{quantity_name, point}}; }
};

} // namespace

std::unique_ptr<CheckType> parse_min_distance(const JsonNode &node, const Manifest &m) {
   // "step" is final_distance's; min_distance has always accepted (and ignored) it.
   node.allow_only({"name", "type", "max", "quantity", "point", "unit", "step"});
   auto c = std::make_unique<MinDistance>();
   c->quantity_name = quantity_of(node, "quantity", m);
   c->point = values_for(node, "point", m, c->quantity_name);
   c->degrees = in_degrees(node);
   return c;
}

} // namespace segue::task::checks
