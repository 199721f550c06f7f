// The bundled plugins' learning algorithms and shared support as units, linked directly (not
// through the ABI): GMM EM (ds_lpv), the Lyapunov fit and the stable dynamics fit (ds_lpv), the
// RBF ridge fit (vmp), LWR (dmp), and plugins/support (config readers, model tags, resampling).
#include "dmp/lwr.hpp"
#include "ds_lpv/gmm.hpp"
#include "ds_lpv/lyapunov.hpp"
#include "support/config_readers.hpp"
#include "support/demonstrations.hpp"
#include "support/model_tag.hpp"
#include "vmp/rbf.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

namespace {

// Three well-separated 2-D clusters of 150 points each, seeded.
Matrix clusters(const std::vector<Vector> &means, double sigma, unsigned seed) {
   std::mt19937                     rng(seed);
   std::normal_distribution<double> n(0.0, sigma);
   Matrix                           X(Eigen::Index(150 * means.size()), 2);
   for (std::size_t c = 0; c < means.size(); ++c)
      for (Eigen::Index i = 0; i < 150; ++i) {
         const Eigen::Index r = Eigen::Index(c) * 150 + i;
         X(r, 0) = means[c][0] + n(rng);
         X(r, 1) = means[c][1] + n(rng);
      }
   return X;
}

// Samples of x' = A x (exact steps of Euler at dt = 1e-3, kept every 20th) from `starts`:
// rows of X, Xdot, and each trajectory's rows in order.
struct Flow {
   Matrix                                 X, Xdot;
   std::vector<std::vector<Eigen::Index>> paths;
};
Flow linear_flow(const Matrix &A, const std::vector<Vector> &starts) {
   std::vector<Vector> xs;
   Flow                f;
   for (const auto &s : starts) {
      Vector x = s;
      f.paths.emplace_back();
      for (int n = 0; n < 4000; ++n) {
         if (n % 20 == 0) {
            f.paths.back().push_back(Eigen::Index(xs.size()));
            xs.push_back(x);
         }
         x += 1e-3 * A * x;
      }
   }
   f.X.resize(Eigen::Index(xs.size()), 2);
   for (std::size_t i = 0; i < xs.size(); ++i)
      f.X.row(Eigen::Index(i)) = xs[i].transpose();
   f.Xdot = f.X * A.transpose();
   return f;
}

double largest_symmetric_eigenvalue(const Matrix &M) {
   return Eigen::SelfAdjointEigenSolver<Matrix>(0.5 * (M + M.transpose())).eigenvalues().maxCoeff();
}

segue::Demonstration demonstration(const std::vector<double> &time,
                                   const std::vector<double> &values,
                                   std::size_t                width) {
   return {0, time, values, width};
}

} // namespace

// ---- ds_lpv: GMM EM ----

TEST_CASE("gmm: EM never decreases the log-likelihood and recovers known means", "[ds_lpv][gmm]") {
   using namespace segue::ds_lpv;
   const std::vector<Vector> truth{Vector::Constant(2, 0.0), (Vector(2) << 3.0, 0.0).finished(),
                                   (Vector(2) << 0.0, 3.0).finished()};
   const Matrix              X = clusters(truth, 0.3, 7);
   const double              floor = covariance_floor(X);
   Matrix                    H = initial_responsibilities(X, 3, 1);
   REQUIRE(H.rows() == X.rows());
   CHECK((H.rowwise().sum().array() == 1.0).all()); // hard assignments
   double previous = -std::numeric_limits<double>::infinity();
   for (int it = 0; it < 60; ++it) {
      const Gmm    g = maximization(X, H, floor);
      const double ll = log_likelihood(g, X);
      INFO("iteration " << it);
      CHECK(ll >= previous - 1e-9 * std::abs(ll));
      previous = ll;
      H = posteriors(g, X);
      CHECK(((H.rowwise().sum().array() - 1.0).abs() < 1e-12).all());
   }
   const Gmm g = fit_gmm(X, 3, 1);
   REQUIRE(g.means.size() == 3);
   for (const auto &m : truth) {
      double best = 1e300;
      for (const auto &f : g.means)
         best = std::min(best, (f - m).norm());
      CHECK(best < 0.1);
   }
   for (const double p : g.priors)
      CHECK(p == Approx(1.0 / 3.0).margin(0.02));
   // The final mixture is EM's: its likelihood is the loop's.
   CHECK(log_likelihood(g, X) == Approx(previous).epsilon(1e-12));
}

TEST_CASE("gmm: the same seed gives the same mixture", "[ds_lpv][gmm]") {
   using namespace segue::ds_lpv;
   const Matrix X = clusters({Vector::Zero(2), Vector::Constant(2, 2.0)}, 0.5, 3);
   const Gmm    a = fit_gmm(X, 4, 5), b = fit_gmm(X, 4, 5);
   for (std::size_t k = 0; k < 4; ++k) {
      CHECK(a.priors[k] == b.priors[k]);
      CHECK(a.means[k] == b.means[k]);
      CHECK(a.covariances[k] == b.covariances[k]);
   }
}

// ---- ds_lpv: the Lyapunov fit and the stable dynamics ----

TEST_CASE("lyapunov: P is SPD with trace 1 and V decreases along the fitted flow",
          "[ds_lpv][lyapunov]") {
   using namespace segue::ds_lpv;
   // Stable (eigenvalues -0.5, -0.5) but not in the Euclidean metric: A + A^T is indefinite, so
   // |x|^2 grows somewhere on the data and the fit must find another P.
   const Matrix A = (Matrix(2, 2) << -0.5, 4.0, 0.0, -0.5).finished();
   REQUIRE(largest_symmetric_eigenvalue(A) > 0.0);
   const Flow f =
       linear_flow(A, {(Vector(2) << 1.0, 1.0).finished(), (Vector(2) << -1.0, 0.5).finished(),
                       (Vector(2) << 0.2, -1.0).finished()});
   const auto decreases = [&](const Matrix &P) {
      std::size_t bad = 0;
      for (Eigen::Index n = 0; n < f.X.rows(); ++n)
         if ((2.0 * P * f.X.row(n).transpose()).dot(f.Xdot.row(n)) >= 0.0)
            ++bad;
      return bad;
   };
   REQUIRE(decreases(Matrix::Identity(2, 2)) > 0); // the test can fail: identity is not enough
   for (const int variant : {0, 1}) {
      INFO("variant " << variant);
      const Matrix P = fit_lyapunov(f.X, f.Xdot, 0.05, variant);
      CHECK((P - P.transpose()).norm() == 0.0);
      CHECK(Eigen::SelfAdjointEigenSolver<Matrix>(P).eigenvalues().minCoeff() >= 0.05 - 1e-12);
      CHECK(P.trace() == Approx(1.0).epsilon(1e-12));
      CHECK(decreases(P) == 0);
      for (const auto &path : f.paths) // V(x) = x^T P x along each demonstration
         for (std::size_t i = 1; i < path.size(); ++i) {
            const Vector a = f.X.row(path[i - 1]).transpose(), b = f.X.row(path[i]).transpose();
            CHECK(b.dot(P * b) < a.dot(P * a));
         }
   }
}

TEST_CASE("lyapunov: project_stable lands in {A + A^T <= -2 eps I} and keeps its points",
          "[ds_lpv][lyapunov]") {
   using namespace segue::ds_lpv;
   std::mt19937                           rng(11);
   std::uniform_real_distribution<double> u(-2.0, 2.0);
   for (int trial = 0; trial < 20; ++trial) {
      Matrix A(3, 3);
      for (Eigen::Index i = 0; i < 9; ++i)
         A(i / 3, i % 3) = u(rng);
      const Matrix B = project_stable(A, 0.1);
      CHECK(largest_symmetric_eigenvalue(B) <= -0.1 + 1e-12);
      CHECK((0.5 * (B - B.transpose()) - 0.5 * (A - A.transpose())).norm() < 1e-12); // skew kept
      CHECK((project_stable(B, 0.1) - B).norm() < 1e-12);                            // idempotent
   }
}

TEST_CASE("lyapunov: fit_dynamics recovers a stable linear system", "[ds_lpv][lyapunov]") {
   using namespace segue::ds_lpv;
   const Matrix A = (Matrix(2, 2) << -1.0, 2.0, -2.0, -1.0).finished(); // A + A^T = -2 I
   const Flow   f =
       linear_flow(A, {(Vector(2) << 1.0, 0.0).finished(), (Vector(2) << 0.0, -1.0).finished()});
   const Matrix H = Matrix::Ones(f.X.rows(), 1);
   const auto   fitted = fit_dynamics(f.X, f.Xdot, H, Matrix::Identity(2, 2), 0.1, 2000);
   REQUIRE(fitted.size() == 1);
   CHECK((fitted[0] - A).norm() < 1e-6);
   CHECK(largest_symmetric_eigenvalue(fitted[0]) <= -0.1 + 1e-12);
   // Data from an unstable system: the fit stays in the constraint set.
   const Matrix U = (Matrix(2, 2) << 0.5, 1.0, -1.0, 0.2).finished();
   const Flow   g = linear_flow(U, {(Vector(2) << 0.1, 0.0).finished()});
   const auto   projected =
       fit_dynamics(g.X, g.Xdot, Matrix::Ones(g.X.rows(), 1), Matrix::Identity(2, 2), 0.1, 2000);
   CHECK(largest_symmetric_eigenvalue(projected[0]) <= -0.1 + 1e-12);
}

// ---- vmp: the RBF ridge fit ----

TEST_CASE("rbf: the ridge fit interpolates data in the span of its basis", "[vmp][rbf]") {
   using namespace segue::vmp;
   const std::vector<double> centers = default_centers(20);
   CHECK(centers.front() == Approx(1.2));
   CHECK(centers.back() == Approx(-0.2));
   const Vector xs = canonical_grid(200);
   CHECK(xs[0] == 1.0);
   CHECK(xs[199] == 0.0);
   const double sigma = 0.05, inv = 1.0 / (2.0 * sigma * sigma);
   const Matrix Psi = design_matrix(xs, centers, inv);
   REQUIRE(Psi.rows() == 200);
   REQUIRE(Psi.cols() == 20);
   CHECK(Psi(0, 0) == Approx(std::exp(-0.04 * inv)));
   // F = Psi W for known W: the fit reproduces F with a negligible ridge.
   std::mt19937                     rng(2);
   std::normal_distribution<double> n(0.0, 1.0);
   Matrix                           W(20, 3);
   for (Eigen::Index i = 0; i < W.size(); ++i)
      W.data()[i] = n(rng);
   const Matrix F = Psi * W;
   const Matrix fitted = RidgeFit(Psi, 1e-12).solve(F);
   CHECK((Psi * fitted - F).norm() <= 1e-8 * F.norm());
   // A large ridge shrinks the weights.
   CHECK(RidgeFit(Psi, 10.0).solve(F).norm() < 0.9 * fitted.norm());
}

// ---- dmp: LWR ----

TEST_CASE("lwr: recovers f = w s exactly and a smooth function to a tolerance", "[dmp][lwr]") {
   using namespace segue::dmp;
   const std::size_t         K = 30;
   const double              alpha_x = 25.0 / 3.0;
   const std::vector<double> centers = default_centers(K, alpha_x),
                             widths = default_widths(centers);
   CHECK(centers.front() == 1.0);
   CHECK(centers.back() == Approx(std::exp(-alpha_x)));
   std::vector<double> psi(K);
   // f = w_d s with a different s per sample: every kernel's weight is w_d.
   {
      Lwr lwr(2, K);
      for (int j = 0; j < 400; ++j) {
         const double x = std::exp(-alpha_x * j / 399.0), s = 0.3 + std::sin(double(j));
         basis(x, centers, widths, psi);
         lwr.add(0, psi, s, 1.5 * s);
         lwr.add(1, psi, s, -0.25 * s);
         lwr.add_basis(psi);
      }
      for (const double w : lwr.weights(0, 0.0))
         CHECK(w == Approx(1.5).epsilon(1e-12));
      for (const double w : lwr.weights(1, 0.0))
         CHECK(w == Approx(-0.25).epsilon(1e-12));
   }
   // f = sin(2 pi t) at x = exp(-alpha_x t) (smooth in time, as a forcing term is) with s = 1:
   // the normalised kernel average of the weights reproduces it.
   const auto truth = [&](double x) {
      return std::sin(2.0 * std::numbers::pi * -std::log(x) / alpha_x);
   };
   Lwr lwr(1, K);
   for (int j = 0; j < 2000; ++j) {
      const double x = std::exp(-alpha_x * j / 1999.0);
      basis(x, centers, widths, psi);
      lwr.add(0, psi, 1.0, truth(x));
      lwr.add_basis(psi);
   }
   const std::vector<double> w = lwr.weights(0, 1e-6);
   double                    worst = 0.0; // t in [0.1, 0.9]: away from the one-sided ends
   for (int j = 10; j <= 90; ++j) {
      const double x = std::exp(-alpha_x * j / 100.0);
      basis(x, centers, widths, psi);
      double num = 0.0, den = 0.0;
      for (std::size_t k = 0; k < K; ++k) {
         num += psi[k] * w[k];
         den += psi[k];
      }
      worst = std::max(worst, std::abs(num / den - truth(x)));
   }
   CHECK(worst < 0.03); // measured 0.022 (the bias of a local average of a curved f)
}

// ---- plugins/support ----

TEST_CASE("support: the model tag is read under either key, by one rule", "[support]") {
   using segue::config::Object;
   using segue::plugin_support::check_model_tag;
   const auto check = [](const char *text, const char *written) {
      const nlohmann::json j = nlohmann::json::parse(text);
      Object               model(j, "model");
      check_model_tag(model, "segue.x/1", written);
      model.finish(); // the tag keys present count as read
   };
   CHECK_NOTHROW(check(R"({"type": "segue.x/1"})", "type"));
   CHECK_NOTHROW(check(R"({"format": "segue.x/1"})", "type"));
   CHECK_NOTHROW(check(R"({"type": "segue.x/1"})", "format"));
   CHECK_NOTHROW(check(R"({"type": "segue.x/1", "format": "segue.x/1"})", "format"));
   const auto message = [&](const char *text, const char *written) {
      try {
         check(text, written);
      } catch (const segue::ConfigError &e) {
         return std::string(e.what());
      }
      return std::string("no error");
   };
   CHECK_THAT(message(R"({"format": "segue.y/1"})", "type"),
              Catch::Contains("model.format") && Catch::Contains("expected \"segue.x/1\"") &&
                  Catch::Contains("a model of another skill?"));
   CHECK_THAT(message(R"({"type": "segue.x/1", "format": "segue.y/1"})", "type"),
              Catch::Contains("model.format"));
   CHECK_THAT(message(R"({})", "type"),
              Catch::Contains("model.type") && Catch::Contains("missing"));
   CHECK_THAT(message(R"({})", "format"), Catch::Contains("model.format"));
}

TEST_CASE("support: config readers name the key and the range", "[support]") {
   namespace support = segue::plugin_support;
   const nlohmann::json j = nlohmann::json::parse(
       R"({"k": 300, "x": 0.5, "geometry": "unit_quaternion", "q": [2, 0, 0, 0], "p": [1, 2]})");
   segue::config::Object o(j, "cfg");
   CHECK(support::integer_in(o, "absent", 7, 0, 10) == 7);
   CHECK_THROWS_WITH(support::integer_in(o, "k", 1, 2, 200),
                     Catch::Contains("cfg.k") && Catch::Contains("[2, 200], got 300"));
   CHECK(support::number_in(o, "x", 0.0, 0.0, 1.0) == 0.5);
   CHECK_THROWS_WITH(support::number_in(o, "x", 0.0, 0.6, 1.0), Catch::Contains("cfg.x"));
   CHECK(support::unit_quaternion_geometry(o));
   CHECK_THROWS_WITH(support::point(o, "q", 4, true),
                     Catch::Contains("cfg.q") && Catch::Contains("unit quaternion"));
   CHECK(support::point(o, "p", 2, false) == std::vector<double>{1.0, 2.0});
}

TEST_CASE("support: resampling is linear in time and aligns quaternion signs", "[support]") {
   namespace support = segue::plugin_support;
   const std::vector<double> time{0.0, 0.1, 0.5, 1.0};
   const std::vector<double> line{0.0, 10.0, 1.0,  11.0,
                                  5.0, 15.0, 10.0, 20.0}; // y = 10 t, 10 + 10 t
   const auto                demo = demonstration(time, line, 2);
   const auto out = support::resample_uniform(demo, support::rows_of(demo, 2), 2, 11, false);
   REQUIRE(out.size() == 22);
   for (std::size_t j = 0; j < 11; ++j) {
      CHECK(out[2 * j] == Approx(double(j)).margin(1e-12));
      CHECK(out[2 * j + 1] == Approx(10.0 + double(j)).margin(1e-12));
   }
   // q and -q are the same rotation: the aligned interpolation stays at it.
   const std::vector<double> qt{0.0, 1.0}, qs{1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0};
   const auto                qd = demonstration(qt, qs, 4);
   const auto mid = support::resample_uniform(qd, support::rows_of(qd, 4), 4, 3, true);
   CHECK(mid[4] == Approx(1.0));
   CHECK_THROWS_WITH(support::check_unit_quaternions(
                         demonstration(qt, {1.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0}, 4), "state"),
                     Catch::Contains("demos[0] sample 1 'state'"));
}
