// compose(): the blend problem's structure from the bindings (docs/method.md §1–3, eq. 3–4, 6).
// Checked against properties any correct layout must have, not against a copy of the algorithm.
#include <segue/compose/blend_layout.hpp>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include <malloc.h>

#include <algorithm>
#include <set>

namespace {

using segue::BlendLayout;
using segue::ChannelSpec;
using segue::CompositionError;
using segue::Geometry;
using segue::Level;
using segue::QuantitySpec;
using segue::SkillSpec;

// The pick-and-place structure plus a quaternion quantity driven at velocity level: pick and place
// share position and orientation, close and open share the gripper, spin is alone.
std::vector<QuantitySpec> quantities() {
   return {{"pos", Geometry::euclidean, 2},
           {"ori", Geometry::unit_vector, 2},
           {"grip", Geometry::euclidean, 6},
           {"quat", Geometry::unit_quaternion, 4}};
}

std::vector<SkillSpec> skills() {
   const ChannelSpec pos{"position", Geometry::euclidean, 2, Level::target, "pos"};
   const ChannelSpec ori{"orientation", Geometry::unit_vector, 2, Level::target, "ori"};
   const ChannelSpec grip{"joints", Geometry::euclidean, 6, Level::target, "grip"};
   const ChannelSpec quat{"rotation", Geometry::unit_quaternion, 4, Level::velocity, "quat"};
   return {{"pick", {pos, ori}, -1},
           {"close", {grip}, -1},
           {"place", {ori, pos}, -1}, // channels in another order than pick's
           {"open", {grip}, -1},
           {"spin", {quat}, -1}};
}

std::set<std::set<int>> as_sets(const std::vector<std::vector<int>> &groups) {
   std::set<std::set<int>> out;
   for (const auto &g : groups)
      out.insert(std::set<int>(g.begin(), g.end()));
   return out;
}

std::string composition_error(const std::vector<QuantitySpec> &q, const std::vector<SkillSpec> &s) {
   try {
      segue::compose(q, s);
   } catch (const CompositionError &e) {
      return e.what();
   }
   return "(no CompositionError)";
}

} // namespace

TEST_CASE("compose: z stacks every skill's channels in skill order, in tangent coordinates") {
   const BlendLayout l = segue::compose(quantities(), skills());
   // tangent sizes: pos 2, ori 1 (S^1), grip 6, quat 3
   CHECK(l.n_z == (2 + 1) + 6 + (1 + 2) + 6 + 3);
   CHECK(l.n_y == 2 + 1 + 6 + 3);
   REQUIRE(l.skills.size() == 5);
   int z = 0;
   for (const auto &skill : l.skills) {
      CHECK(skill.z_offset == z);
      int inside = z, state = 0, output = 0;
      for (int c : skill.channels) {
         const auto &ch = l.channels[std::size_t(c)];
         CHECK(ch.z_offset == inside);
         CHECK(ch.state_offset == state);
         CHECK(ch.output_offset == output);
         inside += ch.tangent_dim;
         state += ch.dim;
         output += ch.output_size;
      }
      CHECK(skill.z_dim == inside - z);
      CHECK(skill.state_size == state);
      CHECK(skill.output_size == output);
      z = inside;
   }
   CHECK(z == l.n_z);
   // place binds ori first: its first channel is the 1-wide S^1 block
   const auto &place = l.skills[2];
   CHECK(l.channels[std::size_t(place.channels[0])].quantity == l.quantity_index("ori"));
   CHECK(l.channels[std::size_t(place.channels[0])].tangent_dim == 1);
   // velocity level on a quaternion: the output is the 3-D tangent, the state the 4-D point
   const auto &spin = l.channels[std::size_t(l.skills[4].channels[0])];
   CHECK(spin.output_size == 3);
   CHECK(spin.dim == 4);
   CHECK(l.skills[4].state_size == 4);
}

TEST_CASE("compose: E maps each quantity's y block onto every channel bound to it") {
   const BlendLayout     l = segue::compose(quantities(), skills());
   const Eigen::MatrixXd E(l.E);
   REQUIRE(E.rows() == l.n_z);
   REQUIRE(E.cols() == l.n_y);
   CHECK(l.E.nonZeros() == l.n_z);
   REQUIRE(l.y_of_z.size() == std::size_t(l.n_z));
   // every z entry copies exactly one y entry, the one y_of_z names
   for (int r = 0; r < l.n_z; ++r) {
      CHECK(E.row(r).sum() == 1.0);
      CHECK(E.row(r).cwiseAbs().maxCoeff() == 1.0);
      CHECK(E(r, l.y_of_z[std::size_t(r)]) == 1.0);
   }
   for (const auto &ch : l.channels) {
      const auto &q = l.quantities[std::size_t(ch.quantity)];
      for (int i = 0; i < q.tangent_dim; ++i)
         CHECK(E(ch.z_offset + i, q.y_offset + i) == 1.0);
   }
   // y offsets are consecutive in quantity order
   int y = 0;
   for (const auto &q : l.quantities) {
      CHECK(q.y_offset == y);
      y += q.tangent_dim;
   }
}

TEST_CASE("compose: P's rows are exactly the consistency conditions z = E y") {
   const BlendLayout     l = segue::compose(quantities(), skills());
   const Eigen::MatrixXd P(l.P), E(l.E);
   REQUIRE(P.rows() == l.n_z - l.n_y);
   REQUIRE(P.cols() == l.n_z);
   CHECK(l.P.nonZeros() == 2 * P.rows());
   // every z = E y satisfies P z = 0 ...
   CHECK((P * E).cwiseAbs().maxCoeff() == 0.0);
   // ... and nothing else does: P has full row rank, so its null space is range(E) (dim n_y)
   Eigen::FullPivLU<Eigen::MatrixXd> lu(P);
   CHECK(lu.rank() == P.rows());
   Eigen::FullPivLU<Eigen::MatrixXd> lu_e(E);
   CHECK(lu_e.rank() == l.n_y);
}

TEST_CASE("compose: the projector is the orthogonal projector onto P's null space (eq. 6)") {
   const BlendLayout     l = segue::compose(quantities(), skills());
   const Eigen::MatrixXd Pi = l.dense_projector(), P(l.P), E(l.E);
   REQUIRE(Pi.rows() == l.n_z);
   REQUIRE(Pi.cols() == l.n_z);
   CHECK((Pi * Pi - Pi).cwiseAbs().maxCoeff() < 1e-12);
   CHECK((Pi - Pi.transpose()).cwiseAbs().maxCoeff() < 1e-12);
   CHECK((Pi * P.transpose()).cwiseAbs().maxCoeff() < 1e-12);
   CHECK((Pi * E - E).cwiseAbs().maxCoeff() < 1e-12);  // leaves consistent z alone
   CHECK(std::abs(Pi.trace() - double(l.n_y)) < 1e-9); // rank n_y
   // Π = I − Pᵀ(PPᵀ)⁻¹P, the definition (eq. 6), by a dense solve
   const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(l.n_z, l.n_z);
   const Eigen::MatrixXd by_solve = I - P.transpose() * (P * P.transpose()).ldlt().solve(P);
   CHECK((Pi - by_solve).cwiseAbs().maxCoeff() < 1e-12);
   // the two channels on pos (pick's and place's) are averaged: Π z replaces both by their mean
   Eigen::VectorXd zv = Eigen::VectorXd::Zero(l.n_z);
   const auto     &pick_pos = l.channels[std::size_t(l.skills[0].channels[0])];
   const auto     &place_pos = l.channels[std::size_t(l.skills[2].channels[1])];
   zv[pick_pos.z_offset] = 1.0;
   zv[place_pos.z_offset] = 3.0;
   const Eigen::VectorXd projected = Pi * zv;
   CHECK(projected[pick_pos.z_offset] == Approx(2.0));
   CHECK(projected[place_pos.z_offset] == Approx(2.0));
}

TEST_CASE("compose: project() applies Π without forming it, in place too") {
   const BlendLayout     l = segue::compose(quantities(), skills());
   const Eigen::MatrixXd Pi = l.dense_projector();
   for (unsigned seed = 1; seed <= 5; ++seed) {
      std::srand(seed);
      const Eigen::VectorXd u = Eigen::VectorXd::Random(l.n_z);
      Eigen::VectorXd       r(l.n_z);
      l.project(u, r);
      CHECK((r - Pi * u).cwiseAbs().maxCoeff() < 1e-15);
      Eigen::VectorXd in_place = u;
      l.project(in_place, in_place);
      CHECK(in_place == r);
   }
}

TEST_CASE("compose: a task where no quantity is shared has P empty and Π = I") {
   const BlendLayout l =
       segue::compose({{"a", Geometry::euclidean, 3}, {"b", Geometry::unit_vector, 3}},
                      {{"A", {{"x", Geometry::euclidean, 3, Level::target, "a"}}, -1},
                       {"B", {{"y", Geometry::unit_vector, 3, Level::velocity, "b"}}, -1}});
   CHECK(l.P.rows() == 0);
   CHECK(l.n_z == l.n_y);
   CHECK(l.dense_projector().isIdentity(0.0));
   CHECK(as_sets(l.groups) == std::set<std::set<int>>{{0}, {1}});
}

TEST_CASE("compose: default softmax groups are the connected components of shared quantities") {
   const BlendLayout l = segue::compose(quantities(), skills());
   CHECK(as_sets(l.groups) == std::set<std::set<int>>{{0, 2}, {1, 3}, {4}});
   for (std::size_t g = 0; g < l.groups.size(); ++g)
      for (int k : l.groups[g])
         CHECK(l.skills[std::size_t(k)].group == int(g));

   // a chain a–b, b–c joins all three even though a and c share nothing
   const BlendLayout chain =
       segue::compose({{"q1", Geometry::euclidean, 1},
                       {"q2", Geometry::euclidean, 1},
                       {"q3", Geometry::euclidean, 1}},
                      {{"a", {{"c", Geometry::euclidean, 1, Level::target, "q1"}}, -1},
                       {"c",
                        {{"c", Geometry::euclidean, 1, Level::target, "q3"},
                         {"d", Geometry::euclidean, 1, Level::target, "q2"}},
                        -1},
                       {"b",
                        {{"c", Geometry::euclidean, 1, Level::target, "q1"},
                         {"d", Geometry::euclidean, 1, Level::target, "q2"}},
                        -1}});
   CHECK(as_sets(chain.groups) == std::set<std::set<int>>{{0, 1, 2}});
}

TEST_CASE("compose: explicit groups override the components") {
   auto s = skills();
   s[0].group = 7; // pick and open in group 7 although they share nothing
   s[3].group = 7;
   const BlendLayout l = segue::compose(quantities(), s);
   CHECK(as_sets(l.groups) == std::set<std::set<int>>{{0, 3}, {1}, {2}, {4}});
}

// Two default-grouped skills sharing a quantity are one component even when the first skill bound
// to that quantity carries an explicit group.
TEST_CASE("compose: an explicitly grouped skill does not split the others' component", "[bug]") {
   const ChannelSpec q{"c", Geometry::euclidean, 1, Level::target, "q"};
   const BlendLayout l = segue::compose({{"q", Geometry::euclidean, 1}},
                                        {{"x", {q}, 0}, {"b", {q}, -1}, {"c", {q}, -1}});
   CHECK(as_sets(l.groups) == std::set<std::set<int>>{{0}, {1, 2}});
}

// The many-skills task of docs/robustness.md: 2000 gripper skills on one quantity (n_z = 12 000).
// The layout once held Π and P as dense n_z × n_z matrices: 2.3 GB here. Its structure (E, P, Π) is
// linear in n_z now: what the layout holds on the heap is measured (glibc's mallinfo2; ASan's
// allocator does not report it).
TEST_CASE("compose: the layout of 2000 skills on one quantity holds memory linear in n_z") {
   const ChannelSpec      grip{"joints", Geometry::euclidean, 6, Level::target, "grip"};
   std::vector<SkillSpec> many;
   for (int k = 0; k < 2000; ++k)
      many.push_back({"open" + std::to_string(k), {grip}, -1});
   const std::vector<QuantitySpec> q{{"grip", Geometry::euclidean, 6}};
   const auto                      before = mallinfo2();
   const BlendLayout               l = segue::compose(q, many);
   const auto                      after = mallinfo2();
   REQUIRE(l.n_z == 12000);
   const double held =
       double(after.uordblks + after.hblkhd) - double(before.uordblks + before.hblkhd);
   // 12 000 entries of a few index and value arrays, 2000 skills and channels: well under 8 MB
   CHECK(held < 8e6);
}

TEST_CASE("compose: errors name the skill, channel and quantity at fault") {
   const auto q = quantities();
   auto       s = skills();
   SECTION("undeclared quantity") {
      s[1].channels[0].quantity = "gripper";
      CHECK_THAT(composition_error(q, s),
                 Catch::Matchers::Contains("'close'") && Catch::Matchers::Contains("'gripper'"));
   }
   SECTION("geometry mismatch") {
      s[0].channels[1].quantity =
          "pos"; // orientation (S^1) onto a euclidean quantity; pos bound twice
      s[0].channels[0].quantity = "ori";
      CHECK_THAT(composition_error(q, s),
                 Catch::Matchers::Contains("'pick'") && Catch::Matchers::Contains("'ori'"));
   }
   SECTION("dimension mismatch") {
      s[1].channels[0].dim = 5;
      CHECK_THAT(composition_error(q, s),
                 Catch::Matchers::Contains("'joints'") && Catch::Matchers::Contains("'grip'"));
   }
   SECTION("a quantity bound twice by one skill") {
      s[1].channels.push_back(s[1].channels[0]);
      CHECK_THAT(composition_error(q, s),
                 Catch::Matchers::Contains("twice") && Catch::Matchers::Contains("'grip'"));
   }
   SECTION("a quantity nobody drives") {
      s.pop_back();
      CHECK_THAT(composition_error(q, s), Catch::Matchers::Contains("'quat'"));
   }
   SECTION("a skill without channels") {
      s[4].channels.clear();
      CHECK_THAT(composition_error(q, s), Catch::Matchers::Contains("'spin'"));
   }
}
