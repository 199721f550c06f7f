// evaluate() and skill_weights() are [realtime]: no heap call once the workspace exists (the
// tests' heap counter sees Eigen's malloc too; tests/support/realtime.hpp).
#include "fixtures.hpp"

#include "segue/weights/weights.hpp"

#include <catch2/catch.hpp>

#include "realtime.hpp"

using segue::test::CountingScope;
using segue::test::RealtimeScope;
using namespace segue;
using namespace segue::weights;

TEST_CASE("evaluate and skill_weights do not allocate", "[learn][realtime]") {
   const auto      layout = learn_test::pickplace_layout();
   DiagonalWeights diagonal(layout, {}, 1);
   FullWeights     full(diagonal, {}, 2);
   for (const WeightModel *model :
        {static_cast<const WeightModel *>(&diagonal), static_cast<const WeightModel *>(&full)}) {
      auto            ws = model->make_workspace();
      Eigen::MatrixXd W(18, 18);
      Eigen::VectorXd w(4);
      RealtimeScope   realtime;
      for (int t = 0; t < 100; ++t) {
         model->evaluate(t / 99.0, W, *ws);
         model->skill_weights(t / 99.0, w, *ws);
      }
      CHECK(realtime.count() == 0);
   }
}

TEST_CASE("the counter sees an Eigen allocation", "[learn][realtime]") {
   CountingScope         counter;
   const Eigen::MatrixXd m = Eigen::MatrixXd::Identity(18, 18); // malloc, not operator new
   CHECK(counter.count() >= 1);
   CHECK(m.trace() == 18);
}
