// velocity_dips: the number of pauses inside the motion of a euclidean quantity: maximal runs of
// steps whose speed is below a fraction of its peak, after the motion started and before it ends
// for good. With "skills", only the pauses during which the dominant one of those skills (the
// largest weight) changes count: a robot that stops to hand over from one skill to the next.
#include "support.hpp"

#include "../manifest_refs.hpp"

#include <algorithm>

namespace segue::task::checks {
namespace {

class VelocityDips final : public CheckType {
 public:
   std::string              quantity_name;   // euclidean
   double                   fraction = 0.05; // of the peak speed
   std::vector<std::string> skills;          // empty: every pause counts

   void evaluate(const CheckInputs &in, CheckOutcome &out) const override {
      out.value = dips(in.manifest, in.run);
   }
   std::string quantity() const override { return quantity_name; }

 private:
   double dips(const Manifest &m, const RunRecord &run) const {
      const Eigen::MatrixXd &x = run.quantities[std::size_t(m.quantity_index(quantity_name))];
      const long             n = x.rows() - 1;
      if (n < 1)
         return 0.0;
      Eigen::VectorXd speed(n);
      for (long t = 0; t < n; ++t)
         speed[t] = (x.row(t + 1) - x.row(t)).norm();
      if (!(speed.maxCoeff() > 0.0))
         return 0.0;
      const double threshold = fraction * speed.maxCoeff();
      const auto   k = skill_indices(m, skills);
      // speed[t] is the motion of step t + 1 (record rows are the states after each step): its
      // weights are row t + 1.
      const auto dominant = [&](long t) {
         t = std::min<long>(t + 1, run.skill_weights.rows() - 1);
         int best = -1;
         for (int i : k)
            if (best < 0 || run.skill_weights(t, i) > run.skill_weights(t, best))
               best = i;
         return best;
      };
      int  count = 0;
      long pause = -1; // first step of the current pause, -1: moving (or not started)
      bool started = false;
      for (long t = 0; t < n; ++t) {
         if (speed[t] < threshold) {
            if (started && pause < 0)
               pause = t;
            continue;
         }
         if (pause >= 0) // a pause that ended: the motion goes on
            count += k.empty() || dominant(pause) != dominant(t) ? 1 : 0;
         started = true;
         pause = -1;
      }
      return count;
   }
};

} // namespace

std::unique_ptr<CheckType> parse_velocity_dips(const JsonNode &node, const Manifest &m) {
   node.allow_only({"name", "type", "max", "min", "quantity", "fraction", "skills"});
   auto c = std::make_unique<VelocityDips>();
   c->quantity_name = quantity_of(node, "quantity", m);
   if (find_quantity(m.quantities, c->quantity_name)->spec.geometry != Geometry::euclidean)
      node.at("quantity").fail("velocity_dips needs a euclidean quantity");
   if (node.has("skills"))
      c->skills = skill_names(node.at("skills"), m);
   c->fraction = node.get_number("fraction", c->fraction);
   if (c->fraction <= 0.0 || c->fraction >= 1.0)
      node.at("fraction").fail("expected a fraction of the peak speed in (0, 1)");
   return c;
}

} // namespace segue::task::checks
