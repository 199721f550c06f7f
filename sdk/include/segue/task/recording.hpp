// Demonstrations from joint recordings (docs/demonstrations.md): a CSV of time and joint angles, as
// a robot logs them, made into a demonstration CSV with the task-space columns the manifest's
// demonstration mapping names, through the task's robot model and quantity bindings (forward
// kinematics of every bound quantity). Optional resampling to a uniform rate and a zero-phase
// low-pass filter work on the joint angles, before the forward kinematics, so every row stays the
// pose of a real configuration (unit quaternions, fingers where the joints put them). Used by
// `segue demo` and segue.demo_from_joints.
#pragma once

#include "segue/task/csv_table.hpp"
#include "segue/task/task.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace segue::task {

struct RecordingOptions {
   // The time column in seconds; "" takes 't' or 'time' (one of them).
   std::string time_column;
   // Joint name -> the recording's column, for joints whose column is not named `<joint>` or
   // `q_<joint>`.
   std::map<std::string, std::string> joint_columns;
   // Recording columns that are neither time nor joints (velocities, efforts...): left out. Any
   // other column that is no joint is an error.
   std::vector<std::string> ignore;
   std::optional<double>    rate;   // [Hz] resample the joints linearly to this uniform rate
   std::optional<double>    cutoff; // [Hz] zero-phase low-pass (forward-backward Butterworth 2)
   // The demonstration whose column mapping names the output columns (/training/demonstrations/N);
   // without a training section: `s` and `<quantity>[i]`.
   int demonstration = 0;
   // A joint value further than this outside its limits [rad] gives a warning.
   double limit_tolerance = 0.05;
};

// A time step larger than twice the recording's median step.
struct RecordingGap {
   int    line = 0;     // the file's line of the row after the gap
   double time = 0.0;   // [s] time of the row before the gap
   double length = 0.0; // [s] the time step
};

struct RecordingReport {
   std::string               file;
   long                      rows = 0;          // data rows of the recording
   double                    duration = 0.0;    // [s] last time − first time
   double                    median_dt = 0.0;   // [s]
   double                    rate = 0.0;        // [Hz] 1 / median_dt
   double                    min_dt = 0.0;      // [s]
   double                    max_dt = 0.0;      // [s]
   double                    jitter_rms = 0.0;  // [s] RMS of (dt − median_dt)
   std::vector<RecordingGap> gaps;              // dt > 2 median_dt, in time order
   std::string               time_column;       // as found in the recording
   std::vector<std::string>  joint_columns;     // per robot joint, q order
   long                      output_rows = 0;   // rows of the demonstration
   double                    output_rate = 0.0; // [Hz] its median rate (the --rate when resampled)
   bool                      resampled = false;
   std::optional<double>     cutoff;                    // [Hz] when filtered
   int                       quaternion_sign_flips = 0; // FK sign changes made continuous
   std::vector<std::string>  warnings;                  // one line each, no file prefix
};

struct Demonstration {
   std::vector<std::string> columns; // t, the phase column, q_<joint>..., the quantities' columns
   Eigen::MatrixXd          rows;    // one row per sample
   RecordingReport          report;
};

// The demonstration of `recording` (read_csv) in `task`. Throws InputError naming the file and the
// column or line: no time column, time not strictly increasing, a joint without a column, a column
// that is neither time, a joint nor ignored, fewer than 3 rows, a bad rate or cutoff, a mapping
// whose names clash.
Demonstration
demo_from_joints(const Task &task, const CsvTable &recording, const RecordingOptions &options);

// The demonstration as CSV text (17 significant digits).
std::string demonstration_csv(const Demonstration &demo);

// The report as JSON (`segue demo --json`): recording, rows, duration_s, rate_hz, median_dt_s,
// min_dt_s, max_dt_s, jitter_rms_s, gaps {count, largest_s, at_time_s, at_line, list}, time_column,
// joint_columns, output_rows, output_rate_hz, resampled, cutoff_hz, quaternion_sign_flips,
// columns, warnings.
nlohmann::ordered_json report_json(const Demonstration &demo);

// Zero-phase low-pass of uniformly sampled `x` (sample rate `rate`, cutoff `cutoff` < rate / 2):
// a second-order Butterworth (bilinear, prewarped) run forwards then backwards, over the signal
// extended by odd reflection at both ends and started at rest at its end values. The amplitude
// gain at frequency f is 1 / (1 + (tan(π f / rate) / tan(π cutoff / rate))⁴): 1/2 at the
// cutoff, no phase shift; constants pass unchanged, ramps up to the start-up transient that the
// padding absorbs (below 1e-4 of the ramp's range in tests/task/test_recording.cpp).
Eigen::VectorXd lowpass_zero_phase(const Eigen::VectorXd &x, double rate, double cutoff);

} // namespace segue::task
