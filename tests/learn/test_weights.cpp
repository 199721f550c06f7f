#include "fixtures.hpp"

#include "segue/weights/weights.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <string>

#include <Eigen/Dense>

using namespace segue;
using namespace segue::weights;
using segue::learn_test::numeric_gradient;
using segue::learn_test::relative_error;

namespace {

// Random parameters of a realistic scale, so the full model's off-diagonal blocks are far from 0.
void randomize(WeightModel &model, std::uint64_t seed, double scale) {
   Random          random(seed);
   Eigen::VectorXd theta(model.n_parameters());
   for (int i = 0; i < theta.size(); ++i)
      theta[i] = scale * random.normal();
   model.set_parameters(theta);
}

// d/dθ of L(θ) = Σ_ij C_ij W_ij(s; θ), against finite differences.
double gradient_error(WeightModel &model, double s, std::uint64_t seed) {
   Random          random(seed);
   Eigen::MatrixXd C(model.n_z(), model.n_z());
   for (int i = 0; i < C.size(); ++i)
      C.data()[i] = random.normal();
   auto            ws = model.make_workspace();
   Eigen::VectorXd grad = Eigen::VectorXd::Zero(model.n_parameters());
   model.gradient(s, C, grad, *ws);
   Eigen::VectorXd theta(model.n_parameters());
   model.get_parameters(theta);
   auto            probe = model.clone();
   auto            pws = probe->make_workspace();
   Eigen::MatrixXd W(model.n_z(), model.n_z());
   const auto      numeric = numeric_gradient(
       [&](const Eigen::VectorXd &t) {
          probe->set_parameters(t);
          probe->evaluate(s, W, *pws);
          return (C.array() * W.array()).sum();
       },
       theta);
   return relative_error(grad, numeric);
}

} // namespace

TEST_CASE("Diagonal W: one softmax per group, blocks w_k I", "[learn][weights]") {
   const auto      layout = learn_test::pickplace_layout();
   DiagonalWeights model(layout, {}, 11);
   randomize(model, 4, 1.0);
   auto            ws = model.make_workspace();
   Eigen::MatrixXd W(18, 18);
   Eigen::VectorXd w(4);
   for (double s : {0.0, 0.37, 1.0}) {
      model.evaluate(s, W, *ws);
      model.skill_weights(s, w, *ws);
      CHECK(w[0] + w[1] == Approx(1.0).epsilon(1e-15));
      CHECK(w[2] + w[3] == Approx(1.0).epsilon(1e-15));
      CHECK((w.array() > 0.0).all());
      Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(18, 18);
      for (int k = 0; k < 4; ++k)
         expected.diagonal()
             .segment(layout.skills[k].z_offset, layout.skills[k].z_dim)
             .setConstant(w[k]);
      CHECK(W == expected);
   }
}

TEST_CASE("Diagonal W gradient matches finite differences", "[learn][weights]") {
   const auto      layout = learn_test::pickplace_layout();
   DiagonalWeights model(layout, {}, 2);
   for (double s : {0.1, 0.6})
      CHECK(gradient_error(model, s, 9) < 1e-6);
   randomize(model, 5, 0.7);
   CHECK(gradient_error(model, 0.45, 10) < 1e-6);
}

TEST_CASE("Full W is positive definite with diagonal blocks w_k I", "[learn][weights]") {
   const auto      layout = learn_test::pickplace_layout();
   DiagonalWeights diagonal(layout, {}, 3);
   FullWeights     model(diagonal, {}, 4);
   auto            ws = model.make_workspace();
   Eigen::MatrixXd W(18, 18);
   Eigen::VectorXd w(4);
   for (std::uint64_t seed = 1; seed <= 30; ++seed) {
      randomize(model, seed, 2.0); // large: norms saturate toward v_max, U entries toward ±1
      for (double s : {0.0, 0.5, 1.0}) {
         model.evaluate(s, W, *ws);
         model.skill_weights(s, w, *ws);
         CHECK((W - W.transpose()).cwiseAbs().maxCoeff() == 0.0);
         Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(W);
         // Guard: every Schur complement ⪰ w_k (1 − v_max²) I keeps λ_min(W) away from 0.
         CHECK(eig.eigenvalues().minCoeff() > 1e-6 * w.minCoeff());
         for (int k = 0; k < 4; ++k) {
            const auto &sk = layout.skills[k];
            const auto  block = W.block(sk.z_offset, sk.z_offset, sk.z_dim, sk.z_dim);
            CHECK((block - w[k] * Eigen::MatrixXd::Identity(sk.z_dim, sk.z_dim))
                      .cwiseAbs()
                      .maxCoeff() < 1e-14);
         }
      }
   }
}

TEST_CASE("Full W gradient (through Y, Z and the heads) matches finite differences",
          "[learn][weights]") {
   const auto      layout = learn_test::pickplace_layout();
   DiagonalWeights diagonal(layout, {}, 6);
   FullWeights     model(diagonal, {}, 8);
   CHECK(gradient_error(model, 0.3, 1) < 1e-6); // as initialised: near-diagonal
   randomize(model, 12, 0.8);
   for (double s : {0.05, 0.5, 0.9})
      CHECK(gradient_error(model, s, 2) < 1e-6);
}

TEST_CASE("Full W with coupling 'groups' is block diagonal per softmax group", "[learn][weights]") {
   for (const auto &layout : {learn_test::pickplace_layout(), learn_test::interleaved_layout()}) {
      CAPTURE(layout.n_z);
      DiagonalWeights diagonal(layout, {}, 3);
      FullWeights     all(diagonal, {}, 4);
      FullWeights     model(diagonal, {.coupling = Coupling::groups}, 4);
      CHECK(model.coupling() == Coupling::groups);
      CHECK(model.offdiag().n_outputs() < all.offdiag().n_outputs());
      const int       n = layout.n_z;
      auto            ws = model.make_workspace();
      Eigen::MatrixXd W(n, n);
      Eigen::VectorXd w(4);
      double          same_group = 0.0; // the within-group blocks are learnt, not zero
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
         randomize(model, seed, 2.0);
         for (double s : {0.0, 0.5, 1.0}) {
            model.evaluate(s, W, *ws);
            model.skill_weights(s, w, *ws);
            Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(W);
            CHECK(eig.eigenvalues().minCoeff() > 1e-6 * w.minCoeff());
            for (int j = 0; j < 4; ++j)
               for (int k = 0; k < 4; ++k) {
                  const auto &a = layout.skills[j], &b = layout.skills[k];
                  const auto  block = W.block(a.z_offset, b.z_offset, a.z_dim, b.z_dim);
                  if (a.group != b.group)
                     CHECK(block.cwiseAbs().maxCoeff() == 0.0);
                  else if (j != k) // relative to √(w_j w_k), the scale of that block
                     same_group =
                         std::max(same_group, block.cwiseAbs().maxCoeff() / std::sqrt(w[j] * w[k]));
                  else
                     CHECK((block - w[k] * Eigen::MatrixXd::Identity(a.z_dim, a.z_dim))
                               .cwiseAbs()
                               .maxCoeff() < 1e-14);
               }
         }
      }
      CHECK(same_group > 0.1);
      randomize(model, 12, 0.8);
      for (double s : {0.05, 0.5, 0.9})
         CHECK(gradient_error(model, s, 2) < 1e-6);
   }
}

TEST_CASE("Full model starts close to its diagonal model", "[learn][weights]") {
   const auto      layout = learn_test::pickplace_layout();
   DiagonalWeights diagonal(layout, {}, 6);
   FullWeights     model(diagonal, {}, 8);
   auto            wd = diagonal.make_workspace(), wf = model.make_workspace();
   Eigen::MatrixXd Wd(18, 18), Wf(18, 18);
   diagonal.evaluate(0.4, Wd, *wd);
   model.evaluate(0.4, Wf, *wf);
   CHECK((Wf - Wd).norm() < 0.1 * Wd.norm());
   CHECK((Wf - Wd).norm() > 0.0);
}

TEST_CASE("Weight models round-trip through JSON and check the layout", "[learn][weights]") {
   const auto      layout = learn_test::pickplace_layout();
   DiagonalWeights diagonal(layout, {}, 6);
   FullWeights     full(diagonal, {}, 8);
   randomize(full, 3, 0.5);
   for (const WeightModel *model :
        {static_cast<const WeightModel *>(&diagonal), static_cast<const WeightModel *>(&full)}) {
      const auto json = model->to_json();
      CHECK(json["format"] == "segue.weights");
      CHECK(json["version"] == 1);
      const auto back = weight_model_from_json(json, layout);
      CHECK(back->type() == model->type());
      CHECK(back->to_json().dump() == json.dump());
      auto            w1 = model->make_workspace(), w2 = back->make_workspace();
      Eigen::MatrixXd A(18, 18), B(18, 18);
      model->evaluate(0.7, A, *w1);
      back->evaluate(0.7, B, *w2);
      CHECK(A == B);

      auto renamed = json;
      renamed["skills"][1]["name"] = "drop";
      CHECK_THROWS_WITH(weight_model_from_json(renamed, layout), Catch::Contains("/skills/1/name"));
      auto versioned = json;
      versioned["version"] = 2;
      CHECK_THROWS_WITH(weight_model_from_json(versioned, layout), Catch::Contains("/version"));
   }
}

TEST_CASE("A model file names its weight type as written; the manifest's 'baseline' is refused",
          "[learn][weights]") {
   const auto      layout = learn_test::pickplace_layout();
   DiagonalWeights diagonal(layout, {}, 6);
   auto            json = diagonal.to_json();
   for (const char *type : {"baseline", "Diagonal", ""}) {
      json["type"] = type;
      CHECK_THROWS_WITH(weight_model_from_json(json, layout),
                        std::string("/type: unknown weight model '") + type +
                            "'; expected \"diagonal\", \"full\" or \"phase_table\"");
   }
   json.erase("type");
   CHECK_THROWS_WITH(weight_model_from_json(json, layout),
                     "/type: unknown weight model ''; expected \"diagonal\", \"full\" or "
                     "\"phase_table\"");
}

TEST_CASE("The full model's coupling is kept in its file; older files couple every skill",
          "[learn][weights]") {
   const auto      layout = learn_test::interleaved_layout();
   DiagonalWeights diagonal(layout, {}, 6);
   FullWeights     groups(diagonal, {.coupling = Coupling::groups}, 8);
   FullWeights     all(diagonal, {}, 8);
   randomize(groups, 3, 0.5);
   auto json = groups.to_json();
   CHECK(json["coupling"] == "groups");
   const auto back = weight_model_from_json(json, layout);
   CHECK(static_cast<const FullWeights &>(*back).coupling() == Coupling::groups);
   CHECK(back->to_json().dump() == json.dump());

   auto old = all.to_json();
   CHECK(old["coupling"] == "all");
   old.erase("coupling"); // written before the option existed
   CHECK(static_cast<const FullWeights &>(*weight_model_from_json(old, layout)).coupling() ==
         Coupling::all);

   json["coupling"] = "pairs";
   CHECK_THROWS_WITH(weight_model_from_json(json, layout), Catch::Contains("/coupling: 'pairs'"));
   json["coupling"] = "all"; // the network has the 'groups' output count
   CHECK_THROWS_WITH(weight_model_from_json(json, layout), Catch::Contains("coupling 'all'"));
}
