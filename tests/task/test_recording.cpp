// task::lowpass_zero_phase and task::demo_from_joints (segue/task/recording.hpp) called directly:
// the filter's gain, phase and edges, and the demonstration of an in-memory recording (the CLI's
// cases are tests/demo/demo_test.py).
#include <segue/task/errors.hpp>
#include <segue/task/recording.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using Catch::Matchers::Contains;
using namespace segue::task;

namespace {

const std::string teacher = SEGUE_SOURCE_DIR "/samples/pick_and_place/teacher_diagonal.json";

// A recording of the teacher at times t: every joint at `q` (10 values) but joint `j`, which
// follows `f`.
template <class F>
CsvTable teacher_recording(const Eigen::VectorXd &t, int j, F f, double rest = 0.3) {
   CsvTable table;
   table.file = "recording.csv";
   table.columns = {"t",     "q_arm0", "q_arm1", "q_arm2", "q_arm3", "q_lf0",
                    "q_lf1", "q_lf2",  "q_rf0",  "q_rf1",  "q_rf2"};
   table.rows = Eigen::MatrixXd::Constant(t.size(), 11, rest);
   table.rows.col(0) = t;
   for (long r = 0; r < t.size(); ++r) {
      table.rows(r, 1 + j) = f(t[r]);
      table.lines.push_back(int(r) + 2);
   }
   return table;
}

} // namespace

TEST_CASE("lowpass_zero_phase: gain 1/(1+(tan(pi f/fs)/tan(pi fc/fs))^4), no phase shift") {
   const double fs = 200.0, fc = 10.0;
   const long   n = 4000;
   for (const double f : {2.0, 10.0, 25.0}) {
      Eigen::VectorXd x(n);
      for (long i = 0; i < n; ++i)
         x[i] = std::sin(2 * std::numbers::pi * f * double(i) / fs + 0.7);
      const Eigen::VectorXd y = lowpass_zero_phase(x, fs, fc);
      // amplitude and phase over the middle half, by projection on sin and cos
      double s = 0, c = 0;
      for (long i = n / 4; i < 3 * n / 4; ++i) {
         const double w = 2 * std::numbers::pi * f * double(i) / fs;
         s += y[i] * std::sin(w);
         c += y[i] * std::cos(w);
      }
      s *= 2.0 / double(n / 2);
      c *= 2.0 / double(n / 2);
      const double expected = 1.0 / (1.0 + std::pow(std::tan(std::numbers::pi * f / fs) /
                                                        std::tan(std::numbers::pi * fc / fs),
                                                    4.0));
      CHECK(std::hypot(s, c) == Approx(expected).epsilon(2e-3));
      CHECK(std::atan2(c, s) == Approx(0.7).margin(1e-3));
   }
}

TEST_CASE("lowpass_zero_phase: constants unchanged, ramps to the start-up transient, short input") {
   const long      n = 500;
   Eigen::VectorXd constant = Eigen::VectorXd::Constant(n, -2.5);
   CHECK((lowpass_zero_phase(constant, 100.0, 3.0) - constant).cwiseAbs().maxCoeff() < 1e-12);
   Eigen::VectorXd ramp(n);
   for (long i = 0; i < n; ++i)
      ramp[i] = 0.1 + 0.01 * double(i);
   CHECK((lowpass_zero_phase(ramp, 100.0, 3.0) - ramp).cwiseAbs().maxCoeff() < 1e-4);
   Eigen::VectorXd three(3);
   three << 0.0, 1.0, 0.0;
   const Eigen::VectorXd y = lowpass_zero_phase(three, 100.0, 10.0);
   CHECK(y.allFinite());
   CHECK(y[1] < 1.0);
   CHECK_THROWS_AS(lowpass_zero_phase(three, 100.0, 50.0), std::invalid_argument);
   CHECK_THROWS_AS(lowpass_zero_phase(three, 100.0, 0.0), std::invalid_argument);
}

TEST_CASE("demo_from_joints: the teacher's columns, the phase, joints as themselves") {
   auto            task = load_task(teacher);
   Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(101, 0.0, 1.0);
   // the first arm joint turns 0 -> 1 rad: the wrist's planar orientation angle follows it
   const auto recording = teacher_recording(t, 0, [](double s) { return s; });
   const auto demo = demo_from_joints(task, recording, {});
   const auto col = [&](const std::string &name) {
      const auto it = std::find(demo.columns.begin(), demo.columns.end(), name);
      REQUIRE(it != demo.columns.end());
      return demo.rows.col(long(it - demo.columns.begin()));
   };
   REQUIRE(demo.rows.rows() == 101);
   CHECK(col("s")[0] == 0.0);
   CHECK(col("s")[100] == 1.0);
   CHECK(col("s")[50] == Approx(0.5).margin(1e-15));
   CHECK(col("q_lf0")[7] == 0.3);
   for (long r = 0; r < 101; ++r) {
      // orientation angle = the sum of the arm's joint angles (planar chain, frame wrist = arm3)
      const double angle = t[r] + 3 * 0.3;
      CHECK(col("ori_x")[r] == Approx(std::cos(angle)).margin(1e-12));
      CHECK(col("ori_y")[r] == Approx(std::sin(angle)).margin(1e-12));
   }
   CHECK(demo.report.rate == Approx(100.0));
   CHECK(demo.report.gaps.empty());
   CHECK(demo.report.warnings.empty());
}

TEST_CASE("demo_from_joints: errors name the file and what is wrong") {
   auto                  task = load_task(teacher);
   const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(20, 0.0, 0.19);
   auto                  recording = teacher_recording(t, 0, [](double) { return 0.1; });
   RecordingOptions      options;
   options.rate = 1e9;
   CHECK_THROWS_WITH(demo_from_joints(task, recording, options), Contains("more than 2000000"));
   options = {};
   options.cutoff = 60.0;
   CHECK_THROWS_WITH(demo_from_joints(task, recording, options),
                     Contains("recording.csv: low-pass cutoff 60 Hz: must be below half"));
   options = {};
   options.joint_columns["arm0"] = "q_arm1";
   CHECK_THROWS_WITH(demo_from_joints(task, recording, options),
                     Contains("column 'q_arm0': not the time"));
   options.ignore = {"q_arm0"};
   CHECK_THROWS_WITH(demo_from_joints(task, recording, options),
                     Contains("column 'q_arm1' is given to two joints"));
   recording.rows(5, 0) = recording.rows(4, 0);
   CHECK_THROWS_WITH(demo_from_joints(task, recording, {}),
                     Contains("recording.csv: line 7: column 't': the time must increase"));
}
