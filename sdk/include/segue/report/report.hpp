// The run report: one self-contained HTML file (inline SVG and CSS, no external resources) with
// the plots of a run a user would otherwise make by hand (docs/reports.md): the learned skill
// weights over the phase stacked per softmax group, each quantity demonstrated vs reproduced over
// the phase and per component over time, joint values against their limits, snapshots of a planar
// arm along the run, for a URDF robot a 3-D view (Debian's three.js and the joint frames of every
// step inline, a step slider), and the task checks with pass/fail.
#pragma once

#include <string>

namespace segue::report {

struct ReportOptions {
   // The task manifest of the run; empty: the "manifest" recorded in DIR/metrics.json.
   std::string manifest;
   // The model file the run used, shown in the header; empty: metrics.json's "model", if any.
   std::string model;
};

// Reads DIR/trajectory.csv and DIR/metrics.json (as `segue run` writes them), the manifest and its
// demonstrations, and returns the report's HTML. Throws task::InputError naming the file at fault.
std::string render_report(const std::string &dir, const ReportOptions &options = {});

// render_report() written atomically to DIR/report.html; returns that path.
std::string write_report(const std::string &dir, const ReportOptions &options = {});

} // namespace segue::report
