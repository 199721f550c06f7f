// segue.ds_diffeo through the ABI (issue 19): it follows demonstrations that move away from the
// attractor first (which segue.ds_lpv cuts short), converges from random starts, its Lyapunov
// function V = |Phi(x) - y*|^2 decreases on a dense grid (Phi rebuilt from the model with the
// learning unit), hand-edited models that are not invertible are rejected, goals that spread are
// an error, and every fit records its quality.
#include "ds_diffeo/diffeo.hpp"
#include "skill_metrics.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

using namespace segue::skills_test;
using segue::host::DemonstrationError;

namespace {
// The model's diffeomorphism, rebuilt with the learning unit.
segue::ds_diffeo::Diffeo diffeo_of(const nlohmann::json &model, std::size_t dim) {
   segue::ds_diffeo::Diffeo phi;
   phi.dim = dim;
   for (std::size_t k = 0; k < model["radii"].size(); ++k) {
      segue::ds_diffeo::Bump b;
      for (std::size_t c = 0; c < dim; ++c) {
         b.centre[c] = model["centres"][k][c].get<double>();
         b.vector[c] = model["vectors"][k][c].get<double>();
      }
      b.radius = model["radii"][k].get<double>();
      phi.bumps.push_back(b);
   }
   return phi;
}
} // namespace

TEST_CASE("ds_diffeo: follows non-monotone shapes and converges from random starts",
          "[ds_diffeo]") {
   for (const char *shape : {"hook", "loop", "overshoot", "spiral3d", "angle"}) {
      INFO("shape " << shape);
      const auto  demos = make_family(shape, FamilyOptions{});
      const DsRow r = measure_velocity_ds("segue.ds_diffeo", demos, nlohmann::json::object());
      CHECK(r.spatial <= 0.05);
      CHECK(r.converged == r.starts);
      CHECK(r.worst_final <= 1e-3);
      const auto &q = r.fitted.config["model"]["fit_quality"];
      CHECK(q["random_starts_converged"] == q["random_starts"]);
      CHECK(q["reproduction_percent"].get<double>() <= 5.0);
   }
}

TEST_CASE("ds_lpv: cuts the hook short (the limitation ds_diffeo lifts)", "[ds_lpv]") {
   const auto  demos = make_family("hook", FamilyOptions{});
   const DsRow lpv = measure_velocity_ds("segue.ds_lpv", demos, nlohmann::json::object());
   const DsRow diffeo = measure_velocity_ds("segue.ds_diffeo", demos, nlohmann::json::object());
   CHECK(lpv.spatial > 0.05);
   CHECK(diffeo.spatial < 0.5 * lpv.spatial);
}

TEST_CASE("ds_diffeo: V = |Phi(x) - y*|^2 decreases on a dense grid", "[ds_diffeo]") {
   for (const char *shape : {"loop", "spiral3d"}) {
      INFO("shape " << shape);
      const auto        demos = make_family(shape, FamilyOptions{});
      const std::size_t dim = demos[0].dim;
      const Fitted      f =
          fit_skill("segue.ds_diffeo", "{\"dim\": " + std::to_string(dim) + "}", demos);
      const auto  &model = f.config["model"];
      const auto   phi = diffeo_of(model, dim);
      const auto   attractor = model["attractor"].get<std::vector<double>>();
      const auto   latent = phi.apply({});
      const double size = workspace_size(demos);
      const int    per_axis = dim == 2 ? 101 : 31;
      int          violations = 0, points = 0;
      double       worst_rate = -1e300;
      for (int i = 0; i < per_axis * per_axis * (dim == 3 ? per_axis : 1); ++i) {
         segue::ds_diffeo::Point xi{};
         std::vector<double>     x(dim);
         int                     rest = i;
         for (std::size_t k = 0; k < dim; ++k) {
            xi[k] = size * (-1.0 + 2.0 * double(rest % per_axis) / (per_axis - 1));
            x[k] = attractor[k] + xi[k];
            rest /= per_axis;
         }
         std::array<double, 9> J{};
         const auto            y = phi.apply(xi, J);
         double                V = 0.0;
         for (std::size_t k = 0; k < dim; ++k)
            V += (y[k] - latent[k]) * (y[k] - latent[k]);
         if (V < 1e-20)
            continue;
         // Within a run that started 2 sizes out (progress from there) and as a run's first
         // state (a reset: progress from this point, the slow departure): the rate is positive
         // for every start, so V decreases either way.
         std::vector<double> far = attractor;
         for (double &c : far)
            c += 2.0 * size;
         REQUIRE(f.skill->reset() == SEGUE_OK);
         (void)eval(*f.skill, far, 0.0);
         const auto v = eval(*f.skill, x, 0.0);
         REQUIRE(f.skill->reset() == SEGUE_OK);
         const auto v0 = eval(*f.skill, x, 0.0);
         for (const auto *w : {&v, &v0}) {
            double Vdot = 0.0; // 2 (y - y*)^T J xdot
            for (std::size_t r = 0; r < dim; ++r)
               for (std::size_t c = 0; c < dim; ++c)
                  Vdot += 2.0 * (y[r] - latent[r]) * J[r * 3 + c] * (*w)[c];
            violations += Vdot < 0.0 ? 0 : 1;
            worst_rate = std::max(worst_rate, Vdot / V);
         }
         ++points;
      }
      CHECK(points > 900);
      CHECK(violations == 0);
      CHECK(worst_rate < 0.0);
   }
}

TEST_CASE("ds_diffeo: orientation variant converges to the attractor quaternion", "[ds_diffeo]") {
   const std::array<double, 4> goal{std::cos(0.3), 0.0, std::sin(0.3), 0.0};
   const auto                  demos = make_quaternion_family("arc3d", FamilyOptions{}, goal);
   const Fitted f = fit_skill("segue.ds_diffeo", R"({"geometry": "unit_quaternion"})", demos);
   std::vector<double> q(demos[0].values.begin(), demos[0].values.begin() + 4);
   for (int i = 0; i < 2000; ++i) { // q <- Exp(w dt) q, 10 s
      const auto            w = eval(*f.skill, q, 0.0);
      const double          dt = 0.005, a = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * dt;
      std::array<double, 4> e{1, 0, 0, 0};
      if (a > 0)
         e = {std::cos(a / 2), std::sin(a / 2) * w[0] * dt / a, std::sin(a / 2) * w[1] * dt / a,
              std::sin(a / 2) * w[2] * dt / a};
      const std::array<double, 4> p{q[0], q[1], q[2], q[3]};
      q = {e[0] * p[0] - e[1] * p[1] - e[2] * p[2] - e[3] * p[3],
           e[0] * p[1] + e[1] * p[0] + e[2] * p[3] - e[3] * p[2],
           e[0] * p[2] - e[1] * p[3] + e[2] * p[0] + e[3] * p[1],
           e[0] * p[3] + e[1] * p[2] - e[2] * p[1] + e[3] * p[0]};
   }
   const auto   target = f.config["model"]["attractor"].get<std::vector<double>>();
   const double c =
       std::abs(q[0] * target[0] + q[1] * target[1] + q[2] * target[2] + q[3] * target[3]);
   CHECK(2.0 * std::acos(std::min(1.0, c)) < 1e-3);
}

TEST_CASE("ds_diffeo: a hand-edited model that is not invertible is rejected", "[ds_diffeo]") {
   const auto   demos = make_family("angle", FamilyOptions{});
   const Fitted f = fit_skill("segue.ds_diffeo", R"({"dim": 2})", demos);
   auto         c = f.config;
   const double radius = c["model"]["radii"][0].get<double>();
   c["model"]["vectors"][0] = {radius, 0.0}; // |v| slope / radius = 1.72
   CHECK_THROWS_WITH(registry().create("segue.ds_diffeo", c.dump()),
                     Catch::Contains("model.vectors[0]") && Catch::Contains("not invertible"));
   c = f.config;
   c["model"]["speed"]["rate"][0] = 0.0;
   CHECK_THROWS_WITH(registry().create("segue.ds_diffeo", c.dump()),
                     Catch::Contains("model.speed.rate[0]"));
   c = f.config;
   c["dim"] = 3;
   CHECK_THROWS_WITH(registry().create("segue.ds_diffeo", c.dump()), Catch::Contains("model.dim"));
}

TEST_CASE("DS fits: demonstrations ending at different goals", "[ds_diffeo][ds_lpv][goals]") {
   auto demos = make_family("arc3d", FamilyOptions{});
   for (std::size_t i = 0; i < demos[2].size(); ++i) // demo 2 ends 0.4 away
      demos[2].values[i * 3] += 0.4 * double(i) / double(demos[2].size() - 1);
   for (const char *id : {"segue.ds_diffeo", "segue.ds_lpv"}) {
      INFO(id);
      auto s = registry().create(id, R"({"dim": 3})");
      CHECK_THROWS_WITH(segue::host::fit(*s, to_host(demos)),
                        Catch::Contains("demos[") && Catch::Contains("demos[2]") &&
                            Catch::Contains("0.4 apart") && Catch::Contains("\"goals\": \"mean\""));
      const Fitted f = fit_skill(id, R"({"dim": 3, "goals": "mean"})", demos);
      REQUIRE(f.config["model"].contains("fit_warnings"));
      CHECK_THAT(f.config["model"]["fit_warnings"][0].get<std::string>(),
                 Catch::Contains("demos[2]") && Catch::Contains("mean end"));
      // the untouched family fits without a warning
      const Fitted ok = fit_skill(id, R"({"dim": 3})", make_family("arc3d", FamilyOptions{}));
      CHECK_FALSE(ok.config["model"].contains("fit_warnings"));
      CHECK(ok.config["model"].contains("fit_quality"));
   }
}

TEST_CASE("every fit records its quality in the model", "[fit_quality]") {
   const auto demos = make_family("hook", FamilyOptions{});
   for (const char *id : {"segue.vmp", "segue.dmp", "segue.ds_lpv", "segue.ds_diffeo"}) {
      INFO(id);
      const Fitted f = fit_skill(id, R"({"dim": 2})", demos);
      REQUIRE(f.config["model"].contains("fit_quality"));
      const auto &q = f.config["model"]["fit_quality"];
      CHECK(q["reproduction_percent"].get<double>() > 0.0);
      CHECK(q["worst_demo_reproduction_percent"].get<double>() >=
            q["reproduction_percent"].get<double>() * 0.999);
      CHECK(q["worst_demo"].get<std::size_t>() < demos.size());
   }
   // VMP reproduces the hook within 2 %, the DS skills are told apart by it: ds_lpv cuts it short.
   const Fitted v = fit_skill("segue.vmp", R"({"dim": 2})", demos);
   CHECK(v.config["model"]["fit_quality"]["reproduction_percent"].get<double>() < 2.0);
   const Fitted lpv = fit_skill("segue.ds_lpv", R"({"dim": 2})", demos);
   CHECK(lpv.config["model"]["fit_quality"]["reproduction_percent"].get<double>() > 5.0);
}

TEST_CASE("ds_diffeo: 'duration' scales time only", "[ds_diffeo]") {
   const auto   demos = make_family("loop", FamilyOptions{});
   const Fitted f = fit_skill("segue.ds_diffeo", R"({"dim": 2})", demos);
   const double T = f.config["model"]["duration"].get<double>();
   auto         c = f.config;
   c["max_speed"] = 1e6; // no saturation in either
   auto fast = registry().create("segue.ds_diffeo", c.dump());
   c["duration"] = 2.0 * T;
   auto slow = registry().create("segue.ds_diffeo", c.dump());
   for (const std::vector<double> &x : {std::vector<double>{0.1, 0.2}, {-0.3, 0.05}, {0.4, -0.4}}) {
      const auto a = eval(*fast, x, 0.0), b = eval(*slow, x, 0.0);
      CHECK(b[0] == Approx(0.5 * a[0]).margin(1e-12));
      CHECK(b[1] == Approx(0.5 * a[1]).margin(1e-12));
   }
   c["duration"] = 0.0;
   CHECK_THROWS_WITH(registry().create("segue.ds_diffeo", c.dump()), Catch::Contains("duration"));
}

TEST_CASE("ds_diffeo: spiral_in with 7 x 1000 samples converges from every random start",
          "[ds_diffeo]") {
   // Issue 19's fit-time configuration on the report's seed. Before the compression limit two of
   // the 20 random starts ended 0.51 of the size away: the greedy bumps compounded into regions
   // where det J_Phi fell to ~1e-5 (outside the data), xdot = J^-1 ydot was hundreds of times the
   // speed limit there, and the saturation left the latent radius almost still.
   FamilyOptions o;
   o.demos = 7;
   o.samples = 1000;
   o.seed = 1001;
   const auto  demos = make_family("spiral_in", o);
   const DsRow r = measure_velocity_ds("segue.ds_diffeo", demos, nlohmann::json::object());
   CHECK(r.converged == r.starts);
   CHECK(r.worst_final <= 1e-3);
   CHECK(r.spatial <= 0.05);
   // The cause, directly: det J_Phi over 3x the bounding box (a 60^2 grid) stays near the fit's
   // floor (0.002 at its probe points).
   const auto &model = r.fitted.config["model"];
   const auto  phi = diffeo_of(model, 2);
   const auto  attractor = model["attractor"].get<std::vector<double>>();
   double      lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300}, smallest = 1e300;
   for (const auto &d : demos)
      for (std::size_t i = 0; i < d.size(); ++i)
         for (std::size_t k = 0; k < 2; ++k) {
            lo[k] = std::min(lo[k], d.at(i, k) - attractor[k]);
            hi[k] = std::max(hi[k], d.at(i, k) - attractor[k]);
         }
   for (int a = 0; a < 60; ++a)
      for (int b = 0; b < 60; ++b) {
         const segue::ds_diffeo::Point x{
             0.5 * (lo[0] + hi[0]) + (a / 59.0 - 0.5) * 3.0 * (hi[0] - lo[0]),
             0.5 * (lo[1] + hi[1]) + (b / 59.0 - 0.5) * 3.0 * (hi[1] - lo[1]), 0.0};
         std::array<double, 9> J{};
         phi.apply(x, J);
         smallest = std::min(smallest, J[0] * J[4] - J[1] * J[3]);
      }
   INFO("smallest det J " << smallest);
   CHECK(smallest > 1e-3);
}

TEST_CASE("ds_diffeo: the speed profile timed from each demo's start lowers the timed error",
          "[ds_diffeo]") {
   // seed 1 (development): hook timed error 16.1 % of the workspace before (the profile in the
   // latent radius, linearly interpolated: demos that start a little inside the median start
   // radius skipped the slow departure from rest), 12.6 % with it.
   const auto  demos = make_family("hook", FamilyOptions{});
   const DsRow r = measure_velocity_ds("segue.ds_diffeo", demos, nlohmann::json::object());
   const auto &speed = r.fitted.config["model"]["speed"];
   CHECK(speed["progress"] == "from_start");
   CHECK(speed["interpolation"] == "harmonic");
   CHECK(r.timed < 0.14);
   CHECK(r.spatial <= 0.05);
   CHECK(r.converged == r.starts);
   // Progress from the run's start: a reset starts a new run. From the demo's start the first
   // velocity is the slow departure; the same state later in a run (after a start farther out)
   // moves at the table's rate there, faster.
   const auto               &d = demos[0];
   const std::vector<double> x0(d.values.begin(), d.values.begin() + 2);
   const std::vector<double> far{x0[0] + 0.5 * (x0[0] - d.values[d.values.size() - 2]),
                                 x0[1] + 0.5 * (x0[1] - d.values.back())};
   REQUIRE(r.fitted.skill->reset() == SEGUE_OK);
   const auto first = eval(*r.fitted.skill, x0, 0.0);
   REQUIRE(r.fitted.skill->reset() == SEGUE_OK);
   (void)eval(*r.fitted.skill, far, 0.0);
   const auto   later = eval(*r.fitted.skill, x0, 0.0);
   const double slow = std::hypot(first[0], first[1]), fast = std::hypot(later[0], later[1]);
   INFO("speed at the start " << slow << ", the same state later in a run " << fast);
   CHECK(slow > 0.0);
   CHECK(fast > slow);
}

TEST_CASE("ds_diffeo: model files written before the speed profile's options still load",
          "[ds_diffeo]") {
   // The committed pick-and-place skills (samples/pick_and_place/skills) were fitted before
   // "interpolation" and "progress" existed: they load, with the profile in the latent radius
   // interpolated linearly, as they ran before (tools/behaviour_hashes.sh checks their runs).
   for (const char *file : {"pick_ds_diffeo.json", "place_ds_diffeo.json"}) {
      INFO(file);
      std::ifstream in(std::string(SEGUE_SOURCE_DIR) + "/samples/pick_and_place/skills/" + file);
      REQUIRE(in.good());
      const nlohmann::json c = nlohmann::json::parse(in);
      CHECK_FALSE(c["model"]["speed"].contains("interpolation"));
      CHECK_FALSE(c["model"]["speed"].contains("progress"));
      auto                s = registry().create("segue.ds_diffeo", c.dump());
      const auto          x = c["model"]["attractor"].get<std::vector<double>>();
      std::vector<double> near = x;
      near[0] += 0.05;
      const auto v = eval(*s, near, 0.0);
      CHECK(std::isfinite(v[0]));
   }
   // A new model without the keys runs as the older ones did (linear, in the latent radius).
   const auto demos = make_family("hook", FamilyOptions{});
   Fitted     f = fit_skill("segue.ds_diffeo", R"({"dim": 2})", demos);
   auto       c = f.config;
   c["model"]["speed"].erase("interpolation");
   c["model"]["speed"].erase("progress");
   auto                      old = registry().create("segue.ds_diffeo", c.dump());
   const std::vector<double> x{demos[0].values[0], demos[0].values[1]};
   const auto                a = eval(*f.skill, x, 0.0), b = eval(*old, x, 0.0);
   CHECK(std::hypot(a[0] - b[0], a[1] - b[1]) > 1e-9);
   c["model"]["speed"]["interpolation"] = "cubic";
   CHECK_THROWS_WITH(registry().create("segue.ds_diffeo", c.dump()),
                     Catch::Contains("model.speed.interpolation"));
   c["model"]["speed"]["interpolation"] = "linear";
   c["model"]["speed"]["progress"] = "time";
   CHECK_THROWS_WITH(registry().create("segue.ds_diffeo", c.dump()),
                     Catch::Contains("model.speed.progress"));
}
