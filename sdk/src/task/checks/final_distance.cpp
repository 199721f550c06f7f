// final_distance: the distance of a quantity to a point at the last step, or at step "step"
// (geodesic on unit geometries; "unit": "deg" reports degrees).
#include "support.hpp"

#include <limits>
#include <numbers>

namespace segue::task::checks {
namespace {

class FinalDistance final : public CheckType {
 public:
   std::string         quantity_name;
   std::vector<double> point;
   bool                degrees = false;
   int                 step = -1; // -1: the last

   void evaluate(const CheckInputs &in, CheckOutcome &out) const override {
      const int at = step_looked_at(step, in.run);
      if (at >= in.run.steps()) { // the run stopped before the step the check looks at
         out.value = std::numeric_limits<double>::quiet_NaN();
         return;
      }
      out.value = distance_at(in.manifest, in.run, in.manifest.quantity_index(quantity_name), at,
                              as_vector(point));
      if (degrees)
         out.value *= 180.0 / std::numbers::pi;
   }
   std::string             quantity() const override { return quantity_name; }
   std::vector<CheckPoint> points() const override { return {{quantity_name, point}}; }
};

} // namespace

std::unique_ptr<CheckType> parse_final_distance(const JsonNode &node, const Manifest &m) {
   node.allow_only({"name", "type", "max", "quantity", "point", "unit", "step"});
   auto c = std::make_unique<FinalDistance>();
   c->quantity_name = quantity_of(node, "quantity", m);
   c->step = node.get_int("step", -1);
   c->point = values_for(node, "point", m, c->quantity_name);
   c->degrees = in_degrees(node);
   expect_step(node, c->step);
   return c;
}

} // namespace segue::task::checks
