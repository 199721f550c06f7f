// path_rmse: the RMSE, step by step, of the distance between the run's quantity and a training
// demonstration's.
#include "support.hpp"

#include <algorithm>
#include <cmath>

namespace segue::task::checks {
namespace {

class PathRmse final : public CheckType {
 public:
   std::string quantity_name;
   int         demonstration = 0; // index into /training/demonstrations

   void evaluate(const CheckInputs &in, CheckOutcome &out) const override {
      const auto &m = in.manifest;
      const int   qi = m.quantity_index(quantity_name);
      const auto &demo = in.demonstrations.at(std::size_t(demonstration));
      const auto &columns =
          m.training->demonstrations[std::size_t(demonstration)].columns.at(quantity_name);
      const long       rows = std::min<long>(demo.rows.rows(), in.run.steps());
      const auto      &spec = m.quantities[std::size_t(qi)].spec;
      double           sum = 0.0;
      Eigen::VectorXd  demo_value(spec.dim);
      std::vector<int> column_index;
      for (const auto &name : columns)
         column_index.push_back(demo.column(name));
      for (long r = 0; r < rows; ++r) {
         for (int i = 0; i < spec.dim; ++i)
            demo_value[i] = demo.rows(r, column_index[std::size_t(i)]);
         sum += std::pow(distance_at(m, in.run, qi, int(r), demo_value), 2);
      }
      out.value = rows ? std::sqrt(sum / double(rows)) : 0.0;
   }
   std::string quantity() const override { return quantity_name; }
   int         compared_demonstration() const override { return demonstration; }
};

} // namespace

std::unique_ptr<CheckType> parse_path_rmse(const JsonNode &node, const Manifest &m) {
   node.allow_only({"name", "type", "max", "quantity", "demonstration"});
   auto c = std::make_unique<PathRmse>();
   c->quantity_name = quantity_of(node, "quantity", m);
   c->demonstration = node.get_int("demonstration", 0);
   expect_demonstration(node, m, c->demonstration);
   return c;
}

} // namespace segue::task::checks
