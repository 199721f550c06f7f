// grasp_window: the smallest largest-coordinate deviation of a quantity from a target over the
// steps around a reference step of another quantity (its closest approach to a point, or its first
// or last arrival within a radius); the bound is the tolerance.
#include "support.hpp"

#include "../manifest_refs.hpp"

#include <algorithm>
#include <limits>

namespace segue::task::checks {
namespace {

class GraspWindow final : public CheckType {
 public:
   std::string         quantity_name;
   std::vector<double> target;
   double              tolerance = 0.1;
   std::string         near_quantity;         // closest approach of this quantity ...
   std::vector<double> near_point;            // ... to this point
   int                 window = 10;           // ± steps around the reference step
   std::string         side = "around";       // around | before | after | within
   double              near_radius = 0.0;     // > 0: arrivals within this distance of the point
   std::string         near_when = "closest"; // closest | first | last (arrival)

   void evaluate(const CheckInputs &in, CheckOutcome &out) const override {
      out.value = value(in.manifest, in.run);
      out.bound = tolerance;
   }
   std::string             quantity() const override { return quantity_name; }
   std::vector<CheckPoint> points() const override { return {{near_quantity, near_point}}; }

 private:
   // Over the steps the check looks at: around / before / after the reference step, or `within`:
   // from that arrival while the near quantity stays within the radius. NaN when it never
   // arrives.
   double value(const Manifest &m, const RunRecord &run) const {
      const int             qi = m.quantity_index(quantity_name);
      const int             near = m.quantity_index(near_quantity);
      const Eigen::VectorXd p = as_vector(near_point);
      const int             steps = run.steps();
      std::vector<double>   d(static_cast<std::size_t>(steps));
      for (int t = 0; t < steps; ++t)
         d[std::size_t(t)] = distance_at(m, run, near, t, p);
      int reference = -1;
      if (near_when == "closest") {
         reference = int(std::min_element(d.begin(), d.end()) - d.begin());
      } else {
         for (int t = 0; t < steps; ++t) {
            const bool arrives =
                d[std::size_t(t)] <= near_radius && (t == 0 || d[std::size_t(t - 1)] > near_radius);
            if (arrives) {
               reference = t;
               if (near_when == "first")
                  break;
            }
         }
      }
      if (reference < 0 || steps == 0)
         return std::numeric_limits<double>::quiet_NaN();
      int from = reference - window, to = reference + window;
      if (side == "before")
         to = reference;
      else if (side == "after")
         from = reference;
      else if (side == "within") {
         from = to = reference;
         while (to + 1 < steps && d[std::size_t(to + 1)] <= near_radius)
            ++to;
      }
      const Eigen::VectorXd goal = as_vector(target);
      double                best = std::numeric_limits<double>::infinity();
      for (int t = std::max(0, from); t <= std::min(steps - 1, to); ++t)
         best = std::min(best, max_deviation(run, qi, t, goal));
      return best;
   }
};

} // namespace

std::unique_ptr<CheckType> parse_grasp_window(const JsonNode &node, const Manifest &m) {
   node.allow_only({"name", "type", "quantity", "target", "tolerance", "near", "window", "side"});
   auto c = std::make_unique<GraspWindow>();
   c->quantity_name = quantity_of(node, "quantity", m);
   c->target = values_for(node, "target", m, c->quantity_name);
   c->tolerance = node.get_number("tolerance", c->tolerance);
   c->window = node.get_int("window", c->window);
   if (c->window < 0)
      node.at("window").fail("expected a non-negative number of steps");
   c->side = node.get_string("side", c->side);
   if (c->side != "around" && c->side != "before" && c->side != "after" && c->side != "within")
      node.at("side").fail("expected 'around', 'before', 'after' or 'within'");
   const auto near = node.at("near");
   near.allow_only({"quantity", "point", "radius", "when"});
   c->near_radius = near.get_number("radius", 0.0);
   c->near_when = near.get_string("when", c->near_radius > 0.0 ? "first" : "closest");
   if (c->near_radius < 0.0)
      near.at("radius").fail("expected a non-negative distance");
   if (c->near_when != "closest" && c->near_when != "first" && c->near_when != "last")
      near.at("when").fail("expected 'closest', 'first' or 'last'");
   if ((c->near_when != "closest" || c->side == "within") && !(c->near_radius > 0.0))
      near.fail("'first', 'last' and side 'within' need a \"radius\" > 0");
   c->near_quantity = quantity_of(near, "quantity", m);
   c->near_point = near.at("point").as_numbers();
   if (int(c->near_point.size()) != find_quantity(m.quantities, c->near_quantity)->spec.dim)
      near.at("point").fail("wrong number of values for the quantity");
   return c;
}

} // namespace segue::task::checks
