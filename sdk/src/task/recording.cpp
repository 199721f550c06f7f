// Demonstrations from joint recordings (segue/task/recording.hpp, docs/demonstrations.md).
#include "segue/task/recording.hpp"

#include "segue/robot/task_map.hpp"
#include "segue/task/errors.hpp"
#include "segue/task/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>

namespace segue::task {
namespace {

// Resampling to more rows than this is refused (a rate typed in kHz instead of Hz).
constexpr long max_output_rows = 2'000'000;

std::string quoted_list(const std::vector<std::string> &names) {
   std::string out;
   for (const auto &n : names)
      out += fmt::format("{}'{}'", out.empty() ? "" : ", ", n);
   return out;
}

// Where each robot joint is in the recording, and the time column; every other column must be
// ignored explicitly.
struct RecordingColumns {
   int              time = -1;
   std::vector<int> joints; // per robot joint
};

RecordingColumns find_columns(const robot::RobotModel &robot,
                              const CsvTable          &table,
                              const RecordingOptions  &options) {
   const auto index_of = [&](const std::string &name) {
      const auto it = std::find(table.columns.begin(), table.columns.end(), name);
      return it == table.columns.end() ? -1 : int(it - table.columns.begin());
   };
   RecordingColumns c;
   if (!options.time_column.empty()) {
      c.time = table.column(options.time_column); // throws with a did-you-mean
   } else {
      const int t = index_of("t"), time = index_of("time");
      if (t >= 0 && time >= 0)
         throw InputError(
             fmt::format("{}: columns 't' and 'time': which one is the time? (name it: "
                         "time column, --time-column)",
                         table.file));
      c.time = std::max(t, time);
      if (c.time < 0)
         throw InputError(fmt::format(
             "{}: no time column ('t' or 'time', in seconds; name another: --time-column)",
             table.file));
   }
   const auto &names = robot.joint_names();
   for (const auto &[joint, column] : options.joint_columns) {
      if (robot.joint_index(joint) < 0) {
         const std::string hint = closest_match(joint, names);
         throw InputError(fmt::format(
             "{}: joint column mapping '{}={}': the robot has no joint '{}'{}", table.file, joint,
             column, joint, hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint)));
      }
      if (index_of(column) < 0)
         table.column(column); // throws: no such column, with a did-you-mean
   }
   std::vector<std::string> missing;
   for (const auto &joint : names) {
      if (const auto mapped = options.joint_columns.find(joint);
          mapped != options.joint_columns.end()) {
         c.joints.push_back(index_of(mapped->second));
         continue;
      }
      const int plain = index_of(joint), prefixed = index_of("q_" + joint);
      if (plain >= 0 && prefixed >= 0)
         throw InputError(fmt::format("{}: columns '{}' and 'q_{}': which one is joint '{}'? (map "
                                      "it: --joint {}=COLUMN)",
                                      table.file, joint, joint, joint, joint));
      c.joints.push_back(std::max(plain, prefixed));
      if (c.joints.back() < 0)
         missing.push_back(joint);
   }
   for (const auto &name : options.ignore)
      if (index_of(name) < 0)
         table.column(name); // throws: an ignored column that is not there is a typo
   std::vector<std::string> unknown;
   for (int i = 0; i < int(table.columns.size()); ++i) {
      const auto &name = table.columns[std::size_t(i)];
      if (i == c.time || std::find(c.joints.begin(), c.joints.end(), i) != c.joints.end() ||
          std::find(options.ignore.begin(), options.ignore.end(), name) != options.ignore.end())
         continue;
      unknown.push_back(name);
   }
   if (!missing.empty())
      throw InputError(fmt::format(
          "{}: no column for joint{} {} (a column '<joint>' or 'q_<joint>' each, or map one: "
          "--joint JOINT=COLUMN){}",
          table.file, missing.size() == 1 ? "" : "s", quoted_list(missing),
          unknown.empty()
              ? std::string()
              : fmt::format("; the columns that are no joint: {}", quoted_list(unknown))));
   if (!unknown.empty())
      throw InputError(fmt::format(
          "{}: column{} {}: not the time and not a joint of the robot ({}); map {} to a joint "
          "(--joint JOINT=COLUMN) or leave {} out (--ignore {})",
          table.file, unknown.size() == 1 ? "" : "s", quoted_list(unknown), fmt::join(names, ", "),
          unknown.size() == 1 ? "it" : "them", unknown.size() == 1 ? "it" : "them",
          fmt::join(unknown, ",")));
   std::vector<int> seen;
   for (std::size_t j = 0; j < c.joints.size(); ++j) {
      if (std::find(seen.begin(), seen.end(), c.joints[j]) != seen.end() || c.joints[j] == c.time)
         throw InputError(fmt::format("{}: column '{}' is given to two joints (or to the time)",
                                      table.file, table.columns[std::size_t(c.joints[j])]));
      seen.push_back(c.joints[j]);
   }
   return c;
}

double median_of(std::vector<double> v) {
   const std::size_t n = v.size(), mid = n / 2;
   std::nth_element(v.begin(), v.begin() + long(mid), v.end());
   const double upper = v[mid];
   if (n % 2 == 1)
      return upper;
   return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + long(mid)));
}

// Rate, jitter and gaps of the time column; throws on a time that does not increase strictly.
void time_statistics(const CsvTable &table, const Eigen::VectorXd &t, RecordingReport &report) {
   const long n = t.size();
   for (long r = 1; r < n; ++r)
      if (!(t[r] > t[r - 1]))
         throw InputError(fmt::format(
             "{}: line {}: column '{}': the time must increase strictly ({} after {})", table.file,
             table.lines[std::size_t(r)], report.time_column, t[r], t[r - 1]));
   std::vector<double> dt(std::size_t(n - 1));
   for (long r = 1; r < n; ++r)
      dt[std::size_t(r - 1)] = t[r] - t[r - 1];
   report.duration = t[n - 1] - t[0];
   report.median_dt = median_of(dt);
   report.rate = 1.0 / report.median_dt;
   report.min_dt = *std::min_element(dt.begin(), dt.end());
   report.max_dt = *std::max_element(dt.begin(), dt.end());
   double sum = 0.0;
   for (std::size_t i = 0; i < dt.size(); ++i) {
      const double d = dt[i] - report.median_dt;
      sum += d * d;
      if (dt[i] > 2.0 * report.median_dt)
         report.gaps.push_back({table.lines[i + 1], t[long(i)], dt[i]});
   }
   report.jitter_rms = std::sqrt(sum / double(dt.size()));
}

// The joint values beyond their limits by more than the tolerance: one warning per joint.
void check_limits(const robot::RobotModel &robot,
                  const CsvTable          &table,
                  const Eigen::MatrixXd   &q,
                  const RecordingOptions  &options,
                  RecordingReport         &report) {
   for (int j = 0; j < robot.dof(); ++j) {
      const auto &limits = robot.limits()[std::size_t(j)];
      long        outside = 0, worst_row = -1;
      double      worst = 0.0;
      for (long r = 0; r < q.rows(); ++r) {
         const double v = q(r, j);
         const double excess = std::max(limits.lower - v, v - limits.upper);
         if (excess > options.limit_tolerance) {
            ++outside;
            if (excess > worst) {
               worst = excess;
               worst_row = r;
            }
         }
      }
      if (outside > 0)
         report.warnings.push_back(fmt::format(
             "joint '{}' is outside its limits [{:.6g}, {:.6g}] by more than {:g} rad in {} "
             "row{} (worst {:.6g} at line {})",
             robot.joint_names()[std::size_t(j)], limits.lower, limits.upper,
             options.limit_tolerance, outside, outside == 1 ? "" : "s", q(worst_row, j),
             table.lines[std::size_t(worst_row)]));
   }
}

// q linearly interpolated at `times` (increasing, within [t.front(), t.back()]).
Eigen::MatrixXd
interpolate(const Eigen::VectorXd &t, const Eigen::MatrixXd &q, const Eigen::VectorXd &times) {
   Eigen::MatrixXd out(times.size(), q.cols());
   long            hi = 1;
   for (long k = 0; k < times.size(); ++k) {
      while (hi < t.size() - 1 && t[hi] < times[k])
         ++hi;
      const double a = std::clamp((times[k] - t[hi - 1]) / (t[hi] - t[hi - 1]), 0.0, 1.0);
      out.row(k) = (1.0 - a) * q.row(hi - 1) + a * q.row(hi);
   }
   return out;
}

// One pass of the biquad over x (in place), started at rest at x[0].
void biquad(const double b[3], const double a[3], Eigen::VectorXd &x) {
   const double x0 = x[0];
   // Direct form II transposed at rest for a constant input x0 (unit DC gain: output x0).
   double z1 = (b[1] + b[2] - a[1] - a[2]) * x0, z2 = (b[2] - a[2]) * x0;
   for (long i = 0; i < x.size(); ++i) {
      const double in = x[i], out = b[0] * in + z1;
      z1 = b[1] * in - a[1] * out + z2;
      z2 = b[2] * in - a[2] * out;
      x[i] = out;
   }
}

// The demonstration's column names: the phase column and each quantity's columns, as the mapping
// of /training/demonstrations/N gives them.
struct OutputNames {
   std::string                           phase = "s";
   std::vector<std::vector<std::string>> quantities;
};

OutputNames output_names(const Manifest &m, int demonstration) {
   OutputNames names;
   if (!m.training) {
      for (const auto &q : m.quantities) {
         auto &cols = names.quantities.emplace_back();
         for (int i = 0; i < q.spec.dim; ++i)
            cols.push_back(fmt::format("{}[{}]", q.spec.name, i));
      }
      return names;
   }
   const auto &demos = m.training->demonstrations;
   if (demonstration < 0 || demonstration >= int(demos.size()))
      throw InputError(fmt::format("{}: /training/demonstrations: there is no demonstration {} "
                                   "(the manifest has {})",
                                   m.file, demonstration, demos.size()));
   const auto &demo = demos[std::size_t(demonstration)];
   names.phase = demo.phase_column;
   for (const auto &q : m.quantities)
      names.quantities.push_back(demo.columns.at(q.spec.name));
   return names;
}

} // namespace

Eigen::VectorXd lowpass_zero_phase(const Eigen::VectorXd &x, double rate, double cutoff) {
   if (!(rate > 0.0) || !(cutoff > 0.0) || !(cutoff < 0.5 * rate) || !std::isfinite(rate))
      throw std::invalid_argument("lowpass_zero_phase: needs 0 < cutoff < rate / 2");
   const long n = x.size();
   if (n < 2)
      return x;
   const double K = std::tan(std::numbers::pi * cutoff / rate), K2 = K * K;
   const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * K + K2);
   const double b[3] = {K2 * norm, 2.0 * K2 * norm, K2 * norm};
   const double a[3] = {1.0, 2.0 * (K2 - 1.0) * norm, (1.0 - std::numbers::sqrt2 * K + K2) * norm};
   // Odd reflection about the end values: the start-up of each pass happens in the padding. Three
   // periods of the cutoff, at most the signal's length.
   const long      pad = std::min(n - 1, std::max(6L, long(std::ceil(3.0 * rate / cutoff))));
   Eigen::VectorXd y(n + 2 * pad);
   for (long i = 0; i < pad; ++i) {
      y[i] = 2.0 * x[0] - x[pad - i];
      y[n + pad + i] = 2.0 * x[n - 1] - x[n - 2 - i];
   }
   y.segment(pad, n) = x;
   biquad(b, a, y);
   y.reverseInPlace();
   biquad(b, a, y);
   y.reverseInPlace();
   return y.segment(pad, n);
}

Demonstration
demo_from_joints(const Task &task, const CsvTable &recording, const RecordingOptions &options) {
   const Manifest          &m = task.manifest;
   const robot::RobotModel &robot = *task.robot;
   const OutputNames        names = output_names(m, options.demonstration);
   const RecordingColumns   cols = find_columns(robot, recording, options);

   Demonstration    demo;
   RecordingReport &report = demo.report;
   report.file = recording.file;
   report.rows = recording.rows.rows();
   report.time_column = recording.columns[std::size_t(cols.time)];
   for (int c : cols.joints)
      report.joint_columns.push_back(recording.columns[std::size_t(c)]);
   if (report.rows < 3)
      throw InputError(
          fmt::format("{}: {} data rows, at least 3 are needed", recording.file, report.rows));
   const Eigen::VectorXd t = recording.rows.col(cols.time);
   Eigen::MatrixXd       q(report.rows, robot.dof());
   for (int j = 0; j < robot.dof(); ++j)
      q.col(j) = recording.rows.col(cols.joints[std::size_t(j)]);
   time_statistics(recording, t, report);
   check_limits(robot, recording, q, options, report);

   // Resampling, then filtering, both on the joint angles.
   Eigen::VectorXd times = t;
   double          sample_rate = report.rate;
   if (options.rate) {
      const double rate = *options.rate;
      if (!(rate > 0.0) || !std::isfinite(rate))
         throw InputError(fmt::format("{}: resampling rate {} Hz: expected a positive number",
                                      recording.file, rate));
      const double count = std::floor(report.duration * rate * (1.0 + 1e-12)) + 1.0;
      if (count > double(max_output_rows))
         throw InputError(fmt::format("{}: resampling {:.6g} s at {:g} Hz gives {:.0f} rows, more "
                                      "than {} (a rate in Hz?)",
                                      recording.file, report.duration, rate, count,
                                      max_output_rows));
      if (count < 3)
         throw InputError(fmt::format("{}: resampling {:.6g} s at {:g} Hz gives {:.0f} rows, at "
                                      "least 3 are needed",
                                      recording.file, report.duration, rate, count));
      times.resize(long(count));
      for (long k = 0; k < times.size(); ++k)
         times[k] = t[0] + double(k) / rate;
      q = interpolate(t, q, times);
      report.resampled = true;
      sample_rate = rate;
   }
   if (options.cutoff) {
      const double cutoff = *options.cutoff;
      if (!(cutoff > 0.0) || !std::isfinite(cutoff))
         throw InputError(fmt::format("{}: low-pass cutoff {} Hz: expected a positive number",
                                      recording.file, cutoff));
      // (the rate of a recording is estimated: its Nyquist frequency to a relative 1e-9)
      if (!(cutoff < 0.5 * sample_rate * (1.0 - 1e-9)))
         throw InputError(fmt::format("{}: low-pass cutoff {:g} Hz: must be below half the sample "
                                      "rate ({:.6g} Hz)",
                                      recording.file, cutoff, 0.5 * sample_rate));
      // The filter assumes one sample period: refused on a recording whose steps vary by more
      // than 10 % (gaps, jitter) unless it is resampled first.
      if (!report.resampled &&
          (report.max_dt > 1.1 * report.median_dt || report.min_dt < 0.9 * report.median_dt))
         throw InputError(fmt::format(
             "{}: low-pass filtering needs uniform samples, and the time steps range from {:.6g} "
             "to {:.6g} s (median {:.6g} s): resample first (--rate HZ)",
             recording.file, report.min_dt, report.max_dt, report.median_dt));
      for (int j = 0; j < robot.dof(); ++j)
         q.col(j) = lowpass_zero_phase(q.col(j), sample_rate, cutoff);
      report.cutoff = cutoff;
   }
   const long rows = times.size();
   report.output_rows = rows;
   {
      std::vector<double> dt(std::size_t(rows - 1));
      for (long r = 1; r < rows; ++r)
         dt[std::size_t(r - 1)] = times[r] - times[r - 1];
      report.output_rate = report.resampled ? *options.rate : 1.0 / median_of(dt);
   }
   if (const double control = 1.0 / m.execution.dt;
       std::abs(report.output_rate - control) > 0.01 * control)
      report.warnings.push_back(fmt::format(
          "the demonstration's rate ({:.6g} Hz) is not the task's control rate 1/execution.dt "
          "({:.6g} Hz): training takes each row for one control step (resample: --rate {:g})",
          report.output_rate, control, control));
   if (!report.gaps.empty() && report.resampled)
      report.warnings.push_back(fmt::format(
          "{} gap{} in the recording (the largest {:.6g} s) bridged by linear "
          "interpolation",
          report.gaps.size(), report.gaps.size() == 1 ? "" : "s",
          std::max_element(report.gaps.begin(), report.gaps.end(), [](auto &a, auto &b) {
             return a.length < b.length;
          })->length));

   // The columns: t, phase, q_<joint>..., then every quantity's, each name once (a joints
   // quantity mapped to q_<joint> columns is already there). A name the mapping gives to two
   // different values is an error.
   struct Source {
      int joint = -1; // a joint of q, else a value of the task map
      int value = -1;
   };
   std::vector<Source> sources;
   const auto          add = [&](const std::string &name, Source source, const std::string &what) {
      const auto it = std::find(demo.columns.begin(), demo.columns.end(), name);
      if (it == demo.columns.end()) {
         demo.columns.push_back(name);
         sources.push_back(source);
         return;
      }
      const Source &had = sources[std::size_t(it - demo.columns.begin())];
      if (had.joint != source.joint || had.value != source.value)
         throw InputError(fmt::format(
                      "{}: {}: column '{}' of {} is also the name of another "
                               "column of the demonstration",
                      m.file,
             m.training ? fmt::format("/training/demonstrations/{}", options.demonstration)
                                 : std::string("/quantities"),
                      name, what));
   };
   const bool time_named_t =
       std::none_of(names.quantities.begin(), names.quantities.end(),
                    [](auto &c) { return std::find(c.begin(), c.end(), "t") != c.end(); }) &&
       names.phase != "t";
   add(time_named_t ? "t" : "time", {-3, -3}, "the time");
   add(names.phase, {-4, -4}, "the phase");
   for (int j = 0; j < robot.dof(); ++j)
      add("q_" + robot.joint_names()[std::size_t(j)], {j, -1}, "a joint");
   std::vector<robot::TaskQuantity> quantities;
   for (std::size_t i = 0; i < m.quantities.size(); ++i) {
      const auto &spec = m.quantities[i].spec;
      quantities.push_back({spec.name, spec.geometry, spec.dim, task.bindings[i]});
   }
   robot::TaskMap map(task.robot, std::move(quantities));
   for (int i = 0; i < map.size(); ++i) {
      const auto &e = map.entry(i);
      for (int k = 0; k < e.dim; ++k) {
         const Source source = e.kind == robot::BindingKind::joints
                                   ? Source{e.joints[std::size_t(k)], -1}
                                   : Source{-1, e.value_offset + k};
         add(names.quantities[std::size_t(i)][std::size_t(k)], source,
             fmt::format("quantity '{}'", e.name));
      }
   }

   // Forward kinematics of every row. The model gives each quaternion with w >= 0; along the rows
   // the sign follows the previous row's instead (q and -q are one rotation), so the columns are
   // continuous where the rotation passes through w = 0.
   Eigen::MatrixXd   values(rows, map.value_size());
   Eigen::VectorXd   raw_before;
   std::vector<bool> negated(std::size_t(map.size()), false);
   for (long r = 0; r < rows; ++r) {
      map.update(q.row(r).transpose());
      values.row(r) = map.values().transpose();
      for (int i = 0; i < map.size() && r > 0; ++i) {
         const auto &e = map.entry(i);
         if (e.geometry != Geometry::unit_quaternion)
            continue;
         const auto raw = map.values().segment(e.value_offset, 4);
         if (raw.dot(raw_before.segment(e.value_offset, 4)) < 0.0) {
            negated[std::size_t(i)] = !negated[std::size_t(i)];
            ++report.quaternion_sign_flips;
         }
         if (negated[std::size_t(i)])
            values.row(r).segment(e.value_offset, 4) *= -1.0;
      }
      raw_before = map.values();
   }
   demo.rows.resize(rows, long(demo.columns.size()));
   for (std::size_t c = 0; c < demo.columns.size(); ++c) {
      const Source &s = sources[c];
      if (s.joint == -3)
         demo.rows.col(long(c)) = times;
      else if (s.joint == -4)
         demo.rows.col(long(c)) =
             ((times.array() - times[0]) / (times[rows - 1] - times[0])).matrix();
      else if (s.joint >= 0)
         demo.rows.col(long(c)) = q.col(s.joint);
      else
         demo.rows.col(long(c)) = values.col(s.value);
   }
   return demo;
}

std::string demonstration_csv(const Demonstration &demo) {
   fmt::memory_buffer csv;
   fmt::format_to(std::back_inserter(csv), "{}\n", fmt::join(demo.columns, ","));
   for (long r = 0; r < demo.rows.rows(); ++r) {
      for (long c = 0; c < demo.rows.cols(); ++c) {
         if (c > 0)
            csv.push_back(',');
         fmt::format_to(std::back_inserter(csv), "{:.17g}", demo.rows(r, c));
      }
      csv.push_back('\n');
   }
   return fmt::to_string(csv);
}

nlohmann::ordered_json report_json(const Demonstration &demo) {
   const RecordingReport &r = demo.report;
   nlohmann::ordered_json j;
   j["recording"] = r.file;
   j["rows"] = r.rows;
   j["duration_s"] = r.duration;
   j["rate_hz"] = r.rate;
   j["median_dt_s"] = r.median_dt;
   j["min_dt_s"] = r.min_dt;
   j["max_dt_s"] = r.max_dt;
   j["jitter_rms_s"] = r.jitter_rms;
   nlohmann::ordered_json gaps;
   gaps["count"] = r.gaps.size();
   const auto largest = std::max_element(r.gaps.begin(), r.gaps.end(),
                                         [](auto &a, auto &b) { return a.length < b.length; });
   gaps["largest_s"] = nullptr;
   gaps["at_time_s"] = nullptr;
   gaps["at_line"] = nullptr;
   if (largest != r.gaps.end()) {
      gaps["largest_s"] = largest->length;
      gaps["at_time_s"] = largest->time;
      gaps["at_line"] = largest->line;
   }
   gaps["list"] = nlohmann::ordered_json::array();
   for (const auto &g : r.gaps)
      gaps["list"].push_back({{"line", g.line}, {"time_s", g.time}, {"length_s", g.length}});
   j["gaps"] = gaps;
   j["time_column"] = r.time_column;
   j["joint_columns"] = r.joint_columns;
   j["output_rows"] = r.output_rows;
   j["output_rate_hz"] = r.output_rate;
   j["resampled"] = r.resampled;
   j["cutoff_hz"] = r.cutoff ? nlohmann::ordered_json(*r.cutoff) : nlohmann::ordered_json();
   j["quaternion_sign_flips"] = r.quaternion_sign_flips;
   j["columns"] = demo.columns;
   j["warnings"] = r.warnings;
   return j;
}

} // namespace segue::task
