// mean_squared_jerk: the mean over the run of |d³x/dt³|² of a euclidean quantity, by third
// differences of the per-step values; NaN for fewer than 4 steps.
#include "support.hpp"

#include "../manifest_refs.hpp"

#include <fmt/format.h>

#include <limits>

namespace segue::task::checks {
namespace {

class MeanSquaredJerk final : public CheckType {
 public:
   std::string quantity_name; // euclidean

   void evaluate(const CheckInputs &in, CheckOutcome &out) const override {
      const Eigen::MatrixXd &x =
          in.run.quantities[std::size_t(in.manifest.quantity_index(quantity_name))];
      const double dt = in.run.dt;
      const long   n = x.rows() - 3;
      if (n < 1) {
         out.value = std::numeric_limits<double>::quiet_NaN();
         return;
      }
      double sum = 0.0;
      for (long t = 0; t < n; ++t)
         sum +=
             ((x.row(t + 3) - 3.0 * x.row(t + 2) + 3.0 * x.row(t + 1) - x.row(t)) / (dt * dt * dt))
                 .squaredNorm();
      out.value = sum / double(n);
   }
   std::string quantity() const override { return quantity_name; }
};

} // namespace

std::unique_ptr<CheckType> parse_mean_squared_jerk(const JsonNode &node, const Manifest &m) {
   // velocity_dips' keys are named as velocity_dips', before the unknown-key error; the allow list
   // is the keys the check accepts (tests/docs/check_keys.py compares it with the docs).
   for (const char *key : {"fraction", "skills"})
      if (node.has(key))
         node.at(key).fail(fmt::format("only velocity_dips has '{}'", key));
   node.allow_only({"name", "type", "max", "min", "quantity"});
   auto c = std::make_unique<MeanSquaredJerk>();
   c->quantity_name = quantity_of(node, "quantity", m);
   if (find_quantity(m.quantities, c->quantity_name)->spec.geometry != Geometry::euclidean)
      node.at("quantity").fail("mean_squared_jerk needs a euclidean quantity");
   return c;
}

} // namespace segue::task::checks
