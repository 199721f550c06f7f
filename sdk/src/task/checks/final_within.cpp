// final_within: the largest absolute coordinate deviation of a quantity from a target at the last
// step (or at step "step"); without "max", the bound is the tolerance.
#include "support.hpp"

#include <limits>

namespace segue::task::checks {
namespace {

class FinalWithin final : public CheckType {
 public:
   std::string         quantity_name;
   std::vector<double> target;
   double              tolerance = 0.1;
   int                 step = -1; // -1: the last

   void evaluate(const CheckInputs &in, CheckOutcome &out) const override {
      const int at = step_looked_at(step, in.run);
      if (at >= in.run.steps()) { // the run stopped before the step the check looks at
         out.value = std::numeric_limits<double>::quiet_NaN();
         return;
      }
      out.value =
          max_deviation(in.run, in.manifest.quantity_index(quantity_name), at, as_vector(target));
      if (!out.bound)
         out.bound = tolerance;
   }
   std::string quantity() const override { return quantity_name; }
};

} // namespace

std::unique_ptr<CheckType> parse_final_within(const JsonNode &node, const Manifest &m) {
   node.allow_only({"name", "type", "max", "quantity", "target", "tolerance", "step"});
   auto c = std::make_unique<FinalWithin>();
   c->quantity_name = quantity_of(node, "quantity", m);
   c->step = node.get_int("step", -1);
   c->target = values_for(node, "target", m, c->quantity_name);
   c->tolerance = node.get_number("tolerance", c->tolerance);
   expect_step(node, c->step);
   return c;
}

} // namespace segue::task::checks
