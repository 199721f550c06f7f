// segue.gripper: rate-limited close of a five-finger hand against an object, and the grasp
// window reported through segue.status/1.
#include "skill_metrics.hpp"

#include <segue/abi/ext/status.h>

#include <catch2/catch.hpp>

using namespace segue::skills_test;

namespace {

constexpr const char *five_finger = R"({
  "targets": {"open": [0.0, 0.0, 0.0, 0.0, 0.0], "close": [1.4, 1.6, 1.6, 1.6, 1.6]},
  "target": "close", "max_velocity": 1.5,
  "grasp": {"success": [[0.3, 1.2], [0.4, 1.4], [0.4, 1.4], [0.4, 1.4], [0.4, 1.4]]}})";

segue_progress_t progress(segue::host::SkillInstance &s) {
   const auto *ext =
       static_cast<const segue_status_extension_t *>(s.extension(SEGUE_STATUS_EXTENSION_ID));
   REQUIRE(ext != nullptr);
   segue_progress_t p = SEGUE_PROGRESS_FAILED;
   segue_error_t    err{};
   REQUIRE(ext->get_progress(s.raw(), &p, &err) == SEGUE_OK);
   return p;
}

// Closes for 3 s at 100 Hz; each finger stops at `block` (the object) or follows the command.
segue_progress_t
close_on(segue::host::SkillInstance &s, const std::vector<double> &block, bool *was_running) {
   std::vector<double> q(5, 0.0);
   *was_running = false;
   for (int i = 0; i < 300; ++i) {
      const auto desired = eval(s, q, 0.0, i * 0.01, 0.01);
      for (std::size_t k = 0; k < 5; ++k) {
         CHECK(std::abs(desired[k] - q[k]) <= 1.5 * 0.01 + 1e-12); // max_velocity kept
         q[k] = std::min(desired[k], block[k]);
      }
      if (i == 20)
         *was_running = progress(s) == SEGUE_PROGRESS_RUNNING;
   }
   return progress(s);
}

} // namespace

TEST_CASE("gripper: five-finger power grasp reports grasped, converged or failed", "[gripper]") {
   auto s = registry().create("segue.gripper", five_finger);
   CHECK(progress(*s) == SEGUE_PROGRESS_RUNNING);
   bool running = false;
   // An object that stops every finger inside its window.
   CHECK(close_on(*s, {0.8, 0.9, 1.0, 1.0, 0.9}, &running) == SEGUE_PROGRESS_GRASPED);
   CHECK(running);
   s->reset();
   CHECK(progress(*s) == SEGUE_PROGRESS_RUNNING);
   // No object: the fingers reach the close target.
   CHECK(close_on(*s, {9, 9, 9, 9, 9}, &running) == SEGUE_PROGRESS_CONVERGED);
   s->reset();
   // Too large an object: stopped early, outside the window.
   CHECK(close_on(*s, {0.1, 0.2, 0.2, 0.2, 0.2}, &running) == SEGUE_PROGRESS_FAILED);
}

TEST_CASE("gripper: single width joint window; unchanged behaviour without grasp", "[gripper]") {
   auto s = registry().create("segue.gripper",
                              R"({"targets": {"open": [0.04], "close": [0.0]}, "target": "close",
           "grasp": {"joint": 0, "success": [0.015, 0.025]}})");
   CHECK(eval(*s, {0.04}, 0.0) == std::vector<double>{0.0}); // no max_velocity: the target
   (void)eval(*s, {0.02}, 0.0);
   (void)eval(*s, {0.02}, 0.0);
   CHECK(progress(*s) == SEGUE_PROGRESS_GRASPED);
   auto plain = registry().create(
       "segue.gripper",
       R"({"targets": {"open": [0.0, 0.0], "close": [1.0, -1.0]}, "target": "close",
                            "max_velocity": 2.0})");
   CHECK(eval(*plain, {0.0, 0.0}, 0.0, 0.0, 0.1) == std::vector<double>{0.2, -0.2});
   (void)eval(*plain, {0.5, -0.5}, 0.0);
   (void)eval(*plain, {0.5, -0.5}, 0.0); // stopped, but no window: still running
   CHECK(progress(*plain) == SEGUE_PROGRESS_RUNNING);
}

TEST_CASE("gripper: bad grasp configs name the key", "[gripper][errors]") {
   const std::string targets = R"("targets": {"close": [1.0, 1.0]}, )";
   CHECK_THROWS_WITH(
       registry().create("segue.gripper", "{" + targets + R"("grasp": {"success": [[0, 1]]}})"),
       Catch::Contains("grasp.success") && Catch::Contains("2 [lo, hi]"));
   CHECK_THROWS_WITH(
       registry().create("segue.gripper",
                         "{" + targets + R"("grasp": {"joint": 2, "success": [0, 1]}})"),
       Catch::Contains("grasp.joint"));
   CHECK_THROWS_WITH(
       registry().create("segue.gripper",
                         "{" + targets + R"("grasp": {"joint": 0, "success": [1, 0]}})"),
       Catch::Contains("lo <= hi"));
   CHECK_THROWS_WITH(
       registry().create("segue.gripper",
                         "{" + targets + R"("grasp": {"success": [[0, 1], [0, 1]], "speed": 1}})"),
       Catch::Contains("speed"));
}
