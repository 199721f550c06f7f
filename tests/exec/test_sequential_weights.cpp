// SequentialWeights, the manually sequenced baseline: one skill at a time at full weight, the next
// when the running skill's speed falls below a fraction of its peak; other groups keep theirs.
#include <segue/compose/blend_layout.hpp>
#include <segue/exec/executor.hpp>
#include <segue/exec/weight_source.hpp>

#include <catch2/catch.hpp>

#include <stdexcept>
#include <vector>

using segue::BlendLayout;
using segue::ChannelSpec;
using segue::Geometry;
using segue::Level;
using segue::exec::SequentialWeights;
using segue::exec::StepRecord;

namespace {

// reach and place share "pos" (one group), close and open share "grip" (another group).
BlendLayout layout() {
   const ChannelSpec pos{"position", Geometry::euclidean, 2, Level::target, "pos"};
   const ChannelSpec grip{"joints", Geometry::euclidean, 1, Level::target, "grip"};
   return segue::compose(
       {{"pos", Geometry::euclidean, 2}, {"grip", Geometry::euclidean, 1}},
       {{"reach", {pos}, -1}, {"close", {grip}, -1}, {"place", {pos}, -1}, {"open", {grip}, -1}});
}

enum Skill { k_reach = 0, k_close = 1, k_place = 2, k_open = 3 };

// A step whose desired displacement has the given norms for each skill's z block (first entry).
StepRecord step(const BlendLayout &l, std::vector<double> speed_per_skill) {
   StepRecord r;
   r.d = Eigen::VectorXd::Zero(l.n_z);
   for (std::size_t k = 0; k < l.skills.size(); ++k)
      r.d[l.skills[k].z_offset] = speed_per_skill[k];
   return r;
}

Eigen::VectorXd skill_weights(SequentialWeights &w) {
   Eigen::VectorXd out(4);
   w.skill_weights(0.0, out);
   return out;
}

Eigen::VectorXd v(std::vector<double> x) {
   return Eigen::Map<Eigen::VectorXd>(x.data(), Eigen::Index(x.size()));
}

} // namespace

TEST_CASE("sequential weights: skills run in order, switching when the speed falls") {
   const BlendLayout l = layout();
   REQUIRE(l.groups.size() == 2);
   REQUIRE(l.n_z == 6);
   SequentialWeights w(l, {k_reach, k_close, k_place, k_open}, 0.1, 2);

   // Only the first skill runs; the gripper group has not started: weight 0.
   CHECK(w.stage() == 0);
   CHECK(skill_weights(w) == v({1, 0, 0, 0}));
   Eigen::MatrixXd W(6, 6);
   w.weights(0.3, W);
   Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(6);
   diagonal.segment(l.skills[k_reach].z_offset, 2).setOnes();
   CHECK(W.isApprox(Eigen::MatrixXd(diagonal.asDiagonal())));
   CHECK(W.diagonal().sum() == 2.0);

   // Peak 2; the run goes on while the speed stays above 0.1 * 2 = 0.2 (and for min_steps).
   w.observe(step(l, {1.0, 9, 9, 9})); // the other skills' speeds do not matter
   w.observe(step(l, {2.0, 0, 0, 0}));
   w.observe(step(l, {0.5, 0, 0, 0}));
   CHECK(w.stage() == 0);
   w.observe(step(l, {0.15, 0, 0, 0}));
   CHECK(w.stage() == 1);
   // close takes over its group alone; reach (another group) keeps its weight.
   CHECK(skill_weights(w) == v({1, 1, 0, 0}));

   // close: at least min_steps = 2 steps, even when it is slow from the start.
   w.observe(step(l, {0, 0.0, 0, 0}));
   CHECK(w.stage() == 1);
   w.observe(step(l, {0, 1.0, 0, 0}));
   w.observe(step(l, {0, 0.2, 0, 0}));
   CHECK(w.stage() == 1);
   w.observe(step(l, {0, 0.05, 0, 0}));
   CHECK(w.stage() == 2);
   // place replaces reach in the position group; close stays on.
   CHECK(skill_weights(w) == v({0, 1, 1, 0}));
   w.weights(0.9, W);
   CHECK(W.diagonal().segment(l.skills[k_reach].z_offset, 2).isZero());
   CHECK(W.diagonal().segment(l.skills[k_place].z_offset, 2).isOnes());
   CHECK(W(l.skills[k_close].z_offset, l.skills[k_close].z_offset) == 1.0);
   CHECK(W(l.skills[k_open].z_offset, l.skills[k_open].z_offset) == 0.0);

   // The peak is place's own (starts over at 0): 0.5, then 0.04 < 0.05.
   w.observe(step(l, {10, 0, 0.5, 0}));
   w.observe(step(l, {10, 0, 0.06, 0}));
   CHECK(w.stage() == 2);
   w.observe(step(l, {10, 0, 0.04, 0}));
   CHECK(w.stage() == 3);
   CHECK(skill_weights(w) == v({0, 0, 1, 1}));

   // The last skill runs to the end.
   for (int i = 0; i < 10; ++i)
      w.observe(step(l, {0, 0, 0, 0}));
   CHECK(w.stage() == 3);
   CHECK(skill_weights(w) == v({0, 0, 1, 1}));

   // reset starts over.
   w.reset();
   CHECK(w.stage() == 0);
   CHECK(skill_weights(w) == v({1, 0, 0, 0}));
}

TEST_CASE("sequential weights: the speed is the norm of the skill's whole z block") {
   const BlendLayout l = layout();
   SequentialWeights w(l, {k_place, k_reach}, 0.5, 1);
   CHECK(skill_weights(w) == v({0, 0, 1, 0}));
   StepRecord r = step(l, {0, 0, 0, 0});
   r.d.segment(l.skills[k_place].z_offset, 2) << 3.0, 4.0; // norm 5: peak
   w.observe(r);
   CHECK(w.stage() == 0);
   r.d.segment(l.skills[k_place].z_offset, 2) << 2.0, 2.0; // norm 2.83 > 2.5
   w.observe(r);
   CHECK(w.stage() == 0);
   r.d.segment(l.skills[k_place].z_offset, 2) << 1.5, 2.0; // norm 2.5: not above half the peak
   w.observe(r);
   CHECK(w.stage() == 1);
   CHECK(skill_weights(w) == v({1, 0, 0, 0}));
}

TEST_CASE("sequential weights: a skill may come back later in the order") {
   const BlendLayout l = layout();
   SequentialWeights w(l, {k_close, k_open, k_close}, 0.1, 1);
   CHECK(skill_weights(w) == v({0, 1, 0, 0}));
   w.observe(step(l, {0, 0, 0, 0}));
   CHECK(skill_weights(w) == v({0, 0, 0, 1}));
   w.observe(step(l, {0, 0, 0, 0}));
   CHECK(w.stage() == 2);
   CHECK(skill_weights(w) == v({0, 1, 0, 0}));
}

TEST_CASE("sequential weights: constructor errors") {
   const BlendLayout l = layout();
   CHECK_THROWS_AS(SequentialWeights(l, {}), std::invalid_argument);
   CHECK_THROWS_WITH(SequentialWeights(l, {}), "SequentialWeights: the order names no skill");
   CHECK_THROWS_WITH(SequentialWeights(l, {0, 4}), "SequentialWeights: skill index 4 out of range");
   CHECK_THROWS_WITH(SequentialWeights(l, {-1}), "SequentialWeights: skill index -1 out of range");
   CHECK_THROWS_WITH(SequentialWeights(l, {0}, 0.0),
                     "SequentialWeights: speed_fraction must be in (0, 1)");
   CHECK_THROWS_WITH(SequentialWeights(l, {0}, 1.0),
                     "SequentialWeights: speed_fraction must be in (0, 1)");
   CHECK_THROWS_WITH(SequentialWeights(l, {0}, 0.01, 0),
                     "SequentialWeights: min_steps must be at least 1");
   CHECK_NOTHROW(SequentialWeights(l, {3, 2, 1, 0}, 0.99, 1));
}
