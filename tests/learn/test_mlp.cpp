#include "fixtures.hpp"

#include "segue/weights/diagonal_weights.hpp"
#include "segue/weights/mlp.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>

using namespace segue;
using namespace segue::weights;
using segue::learn_test::numeric_gradient;
using segue::learn_test::relative_error;

namespace {

// Scalar test loss L = Σ c_ij y_ij with fixed random c, so dL/dy = c.
struct MlpProbe {
   Mlp             mlp;
   Eigen::MatrixXd x, c;
};

MlpProbe make_probe(Activation activation, std::uint64_t seed) {
   MlpArchitecture arch{{3, 7, 5, 2}, activation, 0.1};
   MlpProbe        probe{Mlp(arch), Eigen::MatrixXd(3, 4), Eigen::MatrixXd(2, 4)};
   Random          random(seed);
   probe.mlp.initialize(random);
   for (int i = 0; i < probe.x.size(); ++i)
      probe.x.data()[i] = random.normal();
   for (int i = 0; i < probe.c.size(); ++i)
      probe.c.data()[i] = random.normal();
   return probe;
}

} // namespace

TEST_CASE("Mlp backward matches central finite differences", "[learn][mlp]") {
   for (auto activation :
        {Activation::silu, Activation::tanh, Activation::leaky_relu, Activation::identity}) {
      CAPTURE(activation_name(activation, 0.1));
      auto probe = make_probe(activation, 7);
      auto cache = probe.mlp.make_cache(4);
      auto loss = [&](const Eigen::VectorXd &theta, const Eigen::MatrixXd &x) {
         Mlp copy = probe.mlp;
         copy.parameters() = theta;
         auto c = copy.make_cache(4);
         copy.forward(x, c);
         return (c.output().array() * probe.c.array()).sum();
      };
      probe.mlp.forward(probe.x, cache);
      Eigen::VectorXd grad = Eigen::VectorXd::Zero(probe.mlp.n_parameters());
      Eigen::MatrixXd d_input(3, 4);
      probe.mlp.backward(probe.c, cache, grad, &d_input);

      const auto numeric =
          numeric_gradient([&](const Eigen::VectorXd &theta) { return loss(theta, probe.x); },
                           probe.mlp.parameters());
      CHECK(relative_error(grad, numeric) < 1e-7);

      Eigen::VectorXd x_flat = Eigen::Map<const Eigen::VectorXd>(probe.x.data(), probe.x.size());
      const auto      numeric_x = numeric_gradient(
          [&](const Eigen::VectorXd &xf) {
             return loss(probe.mlp.parameters(),
                              Eigen::Map<const Eigen::MatrixXd>(xf.data(), 3, 4));
          },
          x_flat);
      const Eigen::VectorXd dx = Eigen::Map<const Eigen::VectorXd>(d_input.data(), d_input.size());
      CHECK(relative_error(dx, numeric_x) < 1e-7);

      // Backward accumulates.
      probe.mlp.forward(probe.x, cache);
      Eigen::VectorXd twice = grad;
      probe.mlp.backward(probe.c, cache, twice);
      CHECK((twice - 2.0 * grad).cwiseAbs().maxCoeff() < 1e-12);
   }
}

TEST_CASE("Mlp JSON round trip and errors", "[learn][mlp]") {
   auto       probe = make_probe(Activation::leaky_relu, 3);
   const auto json = probe.mlp.to_json();
   CHECK(json["activation"] == "leaky_relu(0.1)");
   const Mlp back = Mlp::from_json(json);
   CHECK(back.parameters() == probe.mlp.parameters());
   CHECK(back.architecture().sizes == probe.mlp.architecture().sizes);
   CHECK(back.architecture().negative_slope == 0.1);

   auto bad = json;
   bad["layers"][1]["bias"].push_back(1.0);
   CHECK_THROWS_WITH(Mlp::from_json(bad, "/network"), Catch::Contains("/network/layers/1/bias"));
   bad = json;
   bad["activation"] = "relu6";
   CHECK_THROWS_WITH(Mlp::from_json(bad), Catch::Contains("unknown activation 'relu6'"));
}

TEST_CASE("Random is portable and shuffles are permutations", "[learn][random]") {
   // mt19937_64's 10000th output for the default seed is fixed by the standard.
   std::mt19937_64 reference;
   reference.discard(9999);
   CHECK(reference() == 9981545732273789042ull);
   Random a(5), b(5);
   for (int i = 0; i < 100; ++i)
      CHECK(a.uniform() == b.uniform());
   std::vector<int> values(50);
   std::iota(values.begin(), values.end(), 0);
   a.shuffle(values);
   auto sorted = values;
   std::sort(sorted.begin(), sorted.end());
   for (int i = 0; i < 50; ++i)
      CHECK(sorted[i] == i);
   double mean = 0.0, var = 0.0;
   for (int i = 0; i < 20000; ++i) {
      const double x = a.normal();
      mean += x;
      var += x * x;
   }
   CHECK(std::abs(mean / 20000) < 0.03);
   CHECK(std::abs(var / 20000 - 1.0) < 0.05);
}

TEST_CASE("The reference's diagonal policy loads and evaluates like the reference",
          "[learn][mlp]") {
   std::ifstream file(SEGUE_LEARN_TEST_DATA "/seed_diagonal_policy.json");
   REQUIRE(file);
   const auto json = nlohmann::json::parse(file);
   const Mlp  mlp = Mlp::from_json(json);
   REQUIRE(mlp.architecture().sizes == std::vector<int>{1, 20, 20, 4});
   CHECK(mlp.architecture().activation == Activation::silu);

   // Logits and weights computed independently with plain Python (float64) at dev time.
   struct Point {
      double s;
      double logits[4];
      double weights[4];
   };
   const Point points[] = {
       {0.3,
        {88.5070179105013, -88.54347245108487, 0.44834621593438584, 0.6323174792800628},
        {1.0, 1.282180057309057e-77, 0.45413646715349004, 0.5458635328465099}},
       {0.52,
        {-0.19054614176938578, 0.16810028086118167, 3.7699327241035636, -3.830120250314018},
        {0.41128726829876067, 0.5887127317012393, 0.9994998253768277, 0.0005001746231722925}},
       {0.8,
        {-0.7288885018502084, 0.6752770151153474, 0.2632393634593373, -0.318218348358555},
        {0.1971559387570688, 0.8028440612429312, 0.6414027567855918, 0.35859724321440817}},
       {1.0,
        {-0.7166238602472169, 0.5183262703731721, -4.064117999404041, 3.973751536837279},
        {0.22531621160701806, 0.774683788392982, 0.00032289205668058896, 0.9996771079433193}},
   };
   auto            cache = mlp.make_cache(1);
   const auto      layout = learn_test::pickplace_layout();
   DiagonalWeights model(SkillBlocks::from_layout(layout), mlp);
   auto            ws = model.make_workspace();
   Eigen::VectorXd w(4);
   for (const auto &p : points) {
      CAPTURE(p.s);
      Eigen::MatrixXd x(1, 1);
      x(0, 0) = p.s;
      mlp.forward(x, cache);
      for (int k = 0; k < 4; ++k)
         CHECK(cache.output()(k, 0) == Approx(p.logits[k]).epsilon(1e-12));
      model.skill_weights(p.s, w, *ws);
      for (int k = 0; k < 4; ++k) {
         // Weights the reference would underflow toward are floored at ≈ e^−30, never denormal.
         if (p.weights[k] < 1e-13)
            CHECK(w[k] == Approx(std::exp(-30.0) / (1 + std::exp(-30.0))).epsilon(1e-9));
         else
            CHECK(w[k] == Approx(p.weights[k]).epsilon(1e-11).margin(1e-15));
      }
   }
   // s = 0: the reference's place weight is 1.97e-309, a denormal; ours is the floor.
   model.skill_weights(0.0, w, *ws);
   CHECK(w[1] > 1e-14);
   CHECK(std::fpclassify(w[1]) == FP_NORMAL);
   CHECK(w[0] + w[1] == Approx(1.0).epsilon(1e-15));
}
