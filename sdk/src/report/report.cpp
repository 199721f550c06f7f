#include "segue/report/report.hpp"

#include "svg_plot.hpp"

#include "segue/compose/blend_layout.hpp"
#include "segue/files/files.hpp"
#include "segue/robot/description.hpp"
#include "segue/robot/planar_tree.hpp"
#include "segue/robot/urdf_chain.hpp"
#include "segue/task/checks.hpp"
#include "segue/task/csv_table.hpp"
#include "segue/task/errors.hpp"
#include "segue/task/json_reader.hpp"
#include "segue/task/manifest.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

namespace segue::report {
namespace fs = std::filesystem;
namespace {

const char *const palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                               "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
std::string       color(std::size_t i) {
         return palette[i % std::size(palette)];
}

const char *const style = R"(
body { font: 14px/1.4 system-ui, -apple-system, "Segoe UI", "DejaVu Sans", sans-serif; color: #222;
       margin: 24px 32px; background: #fff; }
h1 { font-size: 22px; margin: 0 0 6px; }
h2 { font-size: 17px; margin: 28px 0 8px; border-bottom: 1px solid #ddd; padding-bottom: 4px; }
.meta { color: #555; margin: 2px 0; font-size: 13px; }
.meta code { font-size: 12px; }
.badge { display: inline-block; padding: 2px 10px; border-radius: 10px; font-weight: 600; color: #fff; }
.badge.ok { background: #2e7d32; } .badge.bad { background: #c62828; }
table.checks { border-collapse: collapse; margin-top: 6px; }
table.checks th, table.checks td { border: 1px solid #ddd; padding: 4px 10px; text-align: left; }
table.checks td.num { text-align: right; font-variant-numeric: tabular-nums; }
table.checks th { background: #f5f5f5; }
td.pass { color: #2e7d32; font-weight: 600; } td.fail { color: #c62828; font-weight: 700; }
td.reported { color: #777; }
.plots { display: flex; flex-wrap: wrap; gap: 14px 22px; align-items: flex-start; }
figure { margin: 0; }
figcaption { font-size: 12px; color: #444; }
.legend span.key { display: inline-block; margin-right: 12px; white-space: nowrap; }
.legend i { display: inline-block; width: 14px; height: 10px; margin-right: 4px; vertical-align: -1px; }
.legend i.dash { height: 0; border-top: 2px dashed; margin-bottom: 3px; }
svg.plot { background: #fff; }
svg.plot rect.frame { fill: none; stroke: #999; stroke-width: 1; }
svg.plot line.grid { stroke: #eee; stroke-width: 1; }
svg.plot text { font: 11px system-ui, "DejaVu Sans", sans-serif; fill: #444; }
svg.plot text.title { font-size: 13px; font-weight: 600; fill: #222; }
svg.plot text.label { font-size: 10px; fill: #222; }
.view3d { max-width: 902px; }
.view3d canvas { border: 1px solid #ccc; display: block; cursor: grab; }
.view3d-controls { margin: 6px 0; font-size: 13px; }
.view3d-controls input { width: 640px; vertical-align: middle; }
.view3d-missing { color: #c62828; }
.filmstrip { display: flex; gap: 10px; overflow-x: auto; padding-bottom: 6px; }
.filmstrip img { max-height: 170px; border: 1px solid #ccc; display: block; }
)";

std::vector<double> column(const task::CsvTable &table, const std::string &name) {
   const int           c = table.column(name);
   std::vector<double> v(std::size_t(table.rows.rows()));
   for (long r = 0; r < table.rows.rows(); ++r)
      v[std::size_t(r)] = table.rows(r, c);
   return v;
}

std::string number(const nlohmann::json &v) {
   return v.is_number() ? fmt::format("{:.6g}", v.get<double>()) : std::string("—");
}

struct LegendKey {
   std::string color;
   std::string text;
   bool        dashed = false;
};

std::string legend(const std::vector<LegendKey> &keys) {
   std::string out = R"(<div class="legend">)";
   for (const auto &k : keys)
      out += fmt::format(R"(<span class="key"><i class="{}" style="{}:{}"></i>{}</span>)",
                         k.dashed ? "dash" : "", k.dashed ? "border-color" : "background", k.color,
                         escape_html(k.text));
   return out + "</div>";
}

std::string figure(const SvgPlot &plot, const std::string &caption) {
   // The figure as wide as its plot, so that a long legend wraps instead of widening the row.
   return fmt::format("<figure style=\"width:{:.0f}px\">\n", plot.width()) + plot.render() +
          "<figcaption>" + caption + "</figcaption>\n</figure>\n";
}

struct Demonstration {
   const task::DemonstrationEntry *entry;
   task::CsvTable                  table;
};

struct Inputs {
   std::string                        dir;
   std::string                        manifest_path;
   std::string                        model_path;
   task::Manifest                     manifest;
   nlohmann::json                     metrics;
   task::CsvTable                     run;
   std::vector<Demonstration>         demos;
   std::shared_ptr<robot::RobotModel> robot;
   BlendLayout                        layout;
};

// Softmax groups as the weight model has them: compose() on the manifest's bindings (the channels'
// geometry and size are those of their quantities, which a valid task guarantees).
BlendLayout layout_of(const task::Manifest &m) {
   std::vector<SkillSpec> skills;
   for (const auto &s : m.skills) {
      SkillSpec spec{s.name, {}, s.group};
      for (const auto &[channel, quantity] : s.bind)
         for (const auto &q : m.quantities)
            if (q.spec.name == quantity)
               spec.channels.push_back(
                   {channel, q.spec.geometry, q.spec.dim, Level::target, quantity});
      skills.push_back(std::move(spec));
   }
   try {
      return compose(m.quantity_specs(), skills);
   } catch (const CompositionError &e) {
      throw task::InputError(fmt::format("{}: {}", m.file, e.what()));
   }
}

Inputs read_inputs(const std::string &dir, const ReportOptions &options) {
   Inputs in;
   in.dir = dir;
   const std::string metrics_file = (fs::path(dir) / "metrics.json").string();
   in.metrics = task::read_json_file(metrics_file);
   in.manifest_path = options.manifest;
   if (in.manifest_path.empty()) {
      if (!in.metrics.contains("manifest") || !in.metrics["manifest"].is_string())
         throw task::InputError(fmt::format("{}: no \"manifest\" recorded (written by an older "
                                            "segue run?); give --manifest MANIFEST",
                                            metrics_file));
      in.manifest_path = in.metrics["manifest"].get<std::string>();
   }
   in.model_path = options.model;
   if (in.model_path.empty() && in.metrics.contains("model") && in.metrics["model"].is_string())
      in.model_path = in.metrics["model"].get<std::string>();
   task::Variables variables; // the set-up the run was made in
   if (in.metrics.contains("variables") && in.metrics["variables"].is_object())
      for (auto it = in.metrics["variables"].begin(); it != in.metrics["variables"].end(); ++it)
         variables[it.key()] = *it;
   in.manifest = task::load_manifest(in.manifest_path, variables);
   in.run = task::read_csv((fs::path(dir) / "trajectory.csv").string());
   if (in.manifest.training)
      for (const auto &d : in.manifest.training->demonstrations)
         in.demos.push_back({&d, task::read_csv(d.file)});
   try {
      in.robot = robot::parse_robot(in.manifest.robot,
                                    in.manifest.robot_file == in.manifest.file ? "/robot" : "",
                                    fs::path(in.manifest.robot_file).parent_path().string());
   } catch (const std::exception &e) {
      throw task::InputError(fmt::format("{}: {}", in.manifest.robot_file, e.what()));
   }
   in.layout = layout_of(in.manifest);
   return in;
}

// ---- sections ---------------------------------------------------------------------------------

std::string header_section(const Inputs &in) {
   const auto &checks = in.metrics.value("checks", nlohmann::json::object());
   int         bounded = 0, passed = 0;
   for (auto it = checks.begin(); it != checks.end(); ++it)
      if (!(*it)["bound"].is_null() || !it->value("min", nlohmann::json()).is_null()) {
         ++bounded;
         passed += (*it)["pass"].get<bool>() ? 1 : 0;
      }
   const auto &status = in.metrics.value("status", nlohmann::json::object());
   const bool  ok = status.value("ok", false) && passed == bounded;
   std::string out = fmt::format("<h1>{}</h1>\n", escape_html(in.manifest.name));
   out += fmt::format(
       R"(<p class="meta"><span class="badge {}">{}</span> {} of {} bounded checks pass; {} of {} steps{}</p>)"
       "\n",
       ok ? "ok" : "bad", ok ? "PASS" : "FAIL", passed, bounded,
       number(in.metrics.value("steps", nlohmann::json())),
       number(in.metrics.value("planned_steps", nlohmann::json())),
       status.value("ok", true)
           ? std::string()
           : escape_html(fmt::format(" — stopped: {}", status.value("message", std::string()))));
   out += fmt::format(R"(<p class="meta">manifest <code>{}</code></p>)"
                      "\n",
                      escape_html(fs::absolute(in.manifest_path).lexically_normal().string()));
   if (!in.model_path.empty())
      out += fmt::format(R"(<p class="meta">model <code>{}</code></p>)"
                         "\n",
                         escape_html(in.model_path));
   out += fmt::format(R"(<p class="meta">run <code>{}</code> · weights {} · robot {}</p>)"
                      "\n",
                      escape_html(fs::absolute(in.dir).lexically_normal().string()),
                      escape_html(in.metrics.value("mode", std::string()) == "manual"
                                      ? std::string("manual sequence (no blending)")
                                      : std::string(weights::to_string(in.manifest.weights.type))),
                      escape_html(in.manifest.robot.value("name", in.manifest.robot_file)));
   return out;
}

// One row of a checks table (check, type, what it is on, value, bound, result) from the check's
// entry in metrics.json's `checks`; "missing" when the run has none.
std::string check_row(const nlohmann::json &checks,
                      const std::string    &name,
                      const std::string    &type,
                      const std::string    &on) {
   const auto  it = checks.find(name);
   std::string value = "—", bound = "—", result = "missing", css = "fail";
   if (it != checks.end()) {
      value = number((*it)["value"]);
      const auto &max = (*it)["bound"];
      const auto  min = it->value("min", nlohmann::json());
      const bool  reported = max.is_null() && min.is_null();
      bound = reported        ? "(reported)"
              : min.is_null() ? "≤ " + number(max)
              : max.is_null() ? "≥ " + number(min)
                              : "[" + number(min) + ", " + number(max) + "]";
      const bool pass = (*it)["pass"].get<bool>();
      const auto skipped = it->value("skipped", std::string()); // another set-up's check
      result = !skipped.empty() ? "skipped: " + skipped
               : reported       ? "reported"
                                : (pass ? "pass" : "FAIL");
      css = reported || !skipped.empty() ? "reported" : (pass ? "pass" : "fail");
   }
   return fmt::format(
       R"(<tr><td>{}</td><td>{}</td><td>{}</td><td class="num">{}</td><td class="num">{}</td><td class="{}">{}</td></tr>)"
       "\n",
       escape_html(name), escape_html(type), escape_html(on), value, bound, css,
       escape_html(result));
}

std::string checks_section(const Inputs &in) {
   std::string out = "<h2>Task checks</h2>\n";
   if (in.manifest.checks.empty())
      return out + "<p>The manifest declares no checks.</p>\n";
   out +=
       "<table "
       "class=\"checks\">\n<tr><th>check</th><th>type</th><th>on</th><th>value</th><th>bound</th>"
       "<th>result</th></tr>\n";
   const auto &checks = in.metrics.value("checks", nlohmann::json::object());
   for (const auto &c : in.manifest.checks) {
      const auto quantity = c.parameters->quantity();
      out += check_row(checks, c.name, c.type, quantity.empty() ? "weights" : quantity);
   }
   return out + "</table>\n";
}

const char *sim_check_type(task::SimulationCheckType t) {
   switch (t) {
   case task::SimulationCheckType::object_at_end:
      return "object_at_end";
   case task::SimulationCheckType::object_lifted:
      return "object_lifted";
   case task::SimulationCheckType::object_never_dropped:
      return "object_never_dropped";
   case task::SimulationCheckType::object_off_fixtures:
      return "object_off_fixtures";
   case task::SimulationCheckType::object_contact_force:
      return "object_contact_force";
   case task::SimulationCheckType::objects_in_region:
      return "objects_in_region";
   }
   return "?";
}

std::string base64(const std::string &bytes) {
   static const char *const digits =
       "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
   std::string out;
   out.reserve((bytes.size() + 2) / 3 * 4);
   for (std::size_t i = 0; i < bytes.size(); i += 3) {
      const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
      std::uint32_t     v = 0;
      for (std::size_t k = 0; k < 3; ++k)
         v = (v << 8) | (k < n ? std::uint8_t(bytes[i + k]) : 0u);
      for (std::size_t k = 0; k < 4; ++k)
         out.push_back(k <= n ? digits[(v >> (18 - 6 * k)) & 63u] : '=');
   }
   return out;
}

// A `segue-sim` run (metrics.json's "simulation"): the simulation checks and the frames rendered
// along the run, a filmstrip in step order, each PNG inline.
std::string simulation_section(const Inputs &in) {
   if (!in.metrics.contains("simulation") || !in.metrics["simulation"].is_object())
      return {};
   const auto &sim = in.metrics["simulation"];
   std::string out = "<h2>Simulation checks</h2>\n";
   const auto &checks = in.metrics.value("checks", nlohmann::json::object());
   if (!in.manifest.simulation || in.manifest.simulation->checks.empty()) {
      out += "<p>The manifest declares no simulation checks.</p>\n";
   } else {
      out += "<table class=\"checks\">\n<tr><th>check</th><th>type</th><th>body</th><th>value</"
             "th><th>bound</th><th>result</th></tr>\n";
      const auto &s = *in.manifest.simulation;
      for (const auto &c : s.checks)
         out += check_row(checks, c.name, sim_check_type(c.type),
                          c.bodies.size() > 1 ? fmt::format("{} bodies", c.bodies.size())
                                              : s.bodies[std::size_t(c.body)].name);
      out += "</table>\n";
   }
   if (sim.contains("real_time_factor") && sim["real_time_factor"].is_number())
      out += fmt::format("<p class=\"meta\">{} · real-time factor {:.1f}</p>\n",
                         escape_html(sim.value("engine", std::string("MuJoCo"))),
                         sim["real_time_factor"].get<double>());
   out += "<h2>The run in pictures</h2>\n";
   const auto frames = sim.value("frames", nlohmann::json::array());
   if (frames.empty()) {
      const auto why = sim.value("frames_skipped", nlohmann::json());
      return out + fmt::format("<p>No frames were rendered{}.</p>\n",
                               why.is_string() ? " (" + escape_html(why.get<std::string>()) + ")"
                                               : std::string());
   }
   out += "<div class=\"filmstrip\">\n";
   for (const auto &f : frames) {
      const std::string name = f.value("file", std::string());
      if (name.empty() || name.find('/') != std::string::npos)
         throw task::InputError(
             fmt::format("{}: /simulation/frames: a frame without a plain file name",
                         (fs::path(in.dir) / "metrics.json").string()));
      std::string png;
      try {
         png = files::read_input((fs::path(in.dir) / name).string(), "a frame (PNG)");
      } catch (const files::FileError &e) {
         throw task::InputError(e.what());
      }
      out += fmt::format(
          R"(<figure><img alt="{}" src="data:image/png;base64,{}"><figcaption>phase {:.2f} · t = {:.2f} s · step {}</figcaption></figure>)"
          "\n",
          escape_html(name), base64(png), f.value("phase", 0.0), f.value("time", 0.0),
          f.value("step", 0));
   }
   return out + "</div>\n";
}

// The teacher's weights when a check (weight_rmse) names demonstration columns for every skill of
// the group.
const task::TeacherWeights *teacher_weights(const Inputs &in, const std::vector<int> &group) {
   for (const auto &c : in.manifest.checks) {
      const auto *teacher = c.parameters->teacher_weights();
      if (!teacher || std::size_t(teacher->demonstration) >= in.demos.size())
         continue;
      const bool covers = std::all_of(group.begin(), group.end(), [&](int k) {
         return teacher->columns.count(in.layout.skills[std::size_t(k)].name) > 0;
      });
      if (covers)
         return teacher;
   }
   return nullptr;
}

std::string weights_section(const Inputs &in) {
   std::string out = "<h2>Learned skill weights over the phase</h2>\n<div class=\"plots\">\n";
   const auto  phase = column(in.run, "phase");
   for (std::size_t g = 0; g < in.layout.groups.size(); ++g) {
      const auto            &group = in.layout.groups[g];
      SvgPlot                plot("weights", fmt::format("weights-{}", g), 640, 270);
      std::string            names;
      std::vector<double>    lower(phase.size(), 0.0);
      std::vector<LegendKey> keys;
      double                 top = 1.0;
      for (std::size_t i = 0; i < group.size(); ++i) {
         const auto &name = in.layout.skills[std::size_t(group[i])].name;
         names += (i ? " + " : "") + name;
         const auto          w = column(in.run, "w_" + name);
         std::vector<double> upper(lower);
         for (std::size_t t = 0; t < upper.size(); ++t)
            upper[t] += w[t];
         plot.band(phase, lower, upper, color(std::size_t(group[i])));
         for (double u : upper)
            top = std::max(top, u);
         keys.push_back({color(std::size_t(group[i])), name});
         lower = std::move(upper);
      }
      if (const auto *teacher = teacher_weights(in, group)) {
         const auto         &demo = in.demos[std::size_t(teacher->demonstration)];
         const auto          s = column(demo.table, demo.entry->phase_column);
         std::vector<double> cumulative(s.size(), 0.0);
         for (std::size_t i = 0; i + 1 < group.size(); ++i) {
            const auto w = column(
                demo.table, teacher->columns.at(in.layout.skills[std::size_t(group[i])].name));
            for (std::size_t t = 0; t < s.size(); ++t)
               cumulative[t] += w[t];
            plot.line(s, cumulative, {"#111", 1.6, "5 3", 0.9});
         }
         keys.push_back({"#111",
                         fmt::format("teacher (demonstration {}, dashed)", teacher->demonstration),
                         true});
      }
      plot.set_title(fmt::format("softmax group {}: {}", g, names));
      plot.set_labels("phase s", "weight (stacked)");
      plot.set_x_range(0.0, 1.0);
      plot.set_y_range(0.0, top);
      out += figure(plot, legend(keys));
   }
   return out + "</div>\n";
}

std::vector<std::string> run_columns(const BlendLayout::Quantity &q) {
   std::vector<std::string> names;
   for (int i = 0; i < q.dim; ++i)
      names.push_back(fmt::format("{}[{}]", q.name, i));
   return names;
}

// The points the checks measure a 2-D quantity against, each labelled with the checks that use it.
std::map<std::pair<double, double>, std::string> check_points(const task::Manifest &m,
                                                              const std::string    &quantity) {
   std::map<std::pair<double, double>, std::string> points;
   const auto add = [&](const std::vector<double> &p, const std::string &name) {
      if (p.size() != 2)
         return;
      auto &label = points[{p[0], p[1]}];
      label += (label.empty() ? "" : ", ") + name;
   };
   for (const auto &c : m.checks)
      for (const auto &p : c.parameters->points())
         if (p.quantity == quantity)
            add(p.point, c.name);
   return points;
}

std::string quantities_section(const Inputs &in) {
   std::string out = "<h2>Quantities: demonstrated vs reproduced</h2>\n<div class=\"plots\">\n";
   const auto  phase = column(in.run, "phase");
   for (const auto &entry : in.manifest.quantities) {
      const int   qi = in.layout.quantity_index(entry.spec.name);
      const auto &q = in.layout.quantities[std::size_t(qi)];
      const auto  names = run_columns(q);
      const bool  planar_position =
          q.geometry == Geometry::euclidean && q.dim == 2 && entry.robot.contains("position");
      SvgPlot                plot("quantity", "quantity-" + q.name, 420, 330);
      std::vector<LegendKey> keys;
      if (planar_position) {
         for (std::size_t d = 0; d < in.demos.size(); ++d) {
            const auto &cols = in.demos[d].entry->columns.at(q.name);
            plot.line(column(in.demos[d].table, cols[0]), column(in.demos[d].table, cols[1]),
                      {color(1 + d), 1.6, "6 4", 0.9});
            keys.push_back({color(1 + d), fmt::format("demonstration {}", d), true});
         }
         const auto x = column(in.run, names[0]), y = column(in.run, names[1]);
         plot.line(x, y, {color(0), 2.2, "", 1.0});
         keys.insert(keys.begin(), {color(0), "reproduced (filled dot: end)"});
         if (!x.empty()) {
            plot.marker(x.front(), y.front(), "#fff", "start");
            plot.marker(x.back(), y.back(), color(0));
         }
         for (const auto &[point, label] : check_points(in.manifest, q.name))
            plot.marker(point.first, point.second, "#d62728", label);
         plot.set_equal_aspect();
         plot.set_labels(names[0], names[1]);
         plot.set_title(q.name + ": x–y path");
      } else {
         for (int i = 0; i < q.dim; ++i) {
            for (std::size_t d = 0; d < in.demos.size(); ++d) {
               const auto &cols = in.demos[d].entry->columns.at(q.name);
               plot.line(column(in.demos[d].table, in.demos[d].entry->phase_column),
                         column(in.demos[d].table, cols[std::size_t(i)]),
                         {color(std::size_t(i)), 1.4, "6 4", 0.75});
            }
            plot.line(phase, column(in.run, names[std::size_t(i)]),
                      {color(std::size_t(i)), 2.0, "", 1.0});
            keys.push_back({color(std::size_t(i)), fmt::format("[{}]", i)});
         }
         if (!in.demos.empty())
            keys.push_back({"#555", "demonstrated (dashed), reproduced (solid)", true});
         plot.set_x_range(0.0, 1.0);
         plot.set_labels("phase s", q.name);
         plot.set_title(q.name + " over the phase");
      }
      out += figure(plot, legend(keys));
   }
   return out + "</div>\n";
}

// Every component of every quantity over time, one plot each: what shows a timing error that an x–y
// path hides. The run at its `time` column; a demonstration's row k at k · dt (/execution/dt), the
// step-by-step pairing of path_rmse.
std::string time_section(const Inputs &in) {
   const auto             time = column(in.run, "time");
   const double           dt = in.manifest.execution.dt;
   std::vector<LegendKey> keys{{color(0), "reproduced (solid)"}};
   for (std::size_t d = 0; d < in.demos.size(); ++d)
      keys.push_back({color(1 + d), fmt::format("demonstration {} (dashed)", d), true});
   std::string out = "<h2>Quantities over time: demonstrated vs reproduced</h2>\n" + legend(keys) +
                     fmt::format("<p class=\"meta\">Time: the run's <code>time</code>; a "
                                 "demonstration's row k at k · dt = k · {:g} s, the step-by-step "
                                 "pairing of <code>path_rmse</code>.</p>\n",
                                 dt) +
                     "<div class=\"plots\">\n";
   for (const auto &entry : in.manifest.quantities) {
      const auto &q = in.layout.quantities[std::size_t(in.layout.quantity_index(entry.spec.name))];
      const auto  names = run_columns(q);
      for (int i = 0; i < q.dim; ++i) {
         SvgPlot plot("time", fmt::format("time-{}-{}", q.name, i), 330, 210);
         for (std::size_t d = 0; d < in.demos.size(); ++d) {
            const auto         &cols = in.demos[d].entry->columns.at(q.name);
            const auto          y = column(in.demos[d].table, cols[std::size_t(i)]);
            std::vector<double> t(y.size());
            for (std::size_t k = 0; k < t.size(); ++k)
               t[k] = double(k) * dt;
            plot.line(t, y, {color(1 + d), 1.3, "5 3", 0.85});
         }
         plot.line(time, column(in.run, names[std::size_t(i)]), {color(0), 1.9, "", 1.0});
         plot.set_title(names[std::size_t(i)] + " over time");
         plot.set_labels("time [s]", names[std::size_t(i)]);
         out += figure(plot, "");
      }
   }
   return out + "</div>\n";
}

// ---- the 3-D view -----------------------------------------------------------------------------

// Debian's three.js (libjs-three), inlined at report time; SEGUE_THREE_JS names another copy.
std::string three_js_path() {
   const char *env = std::getenv("SEGUE_THREE_JS");
   return env && *env ? env : "/usr/share/javascript/three/three.min.js";
}

// The file's text; empty, with `why`, when it cannot be read (files::read_input: a regular file
// within the input limit) or cannot sit inside a <script>.
std::string read_script(const std::string &path, std::string &why) {
   std::string s;
   try {
      s = files::read_input(path, "three.js");
   } catch (const std::exception &e) {
      why = std::filesystem::exists(path) ? e.what() : "not found";
      return {};
   }
   std::string lower = s;
   std::transform(lower.begin(), lower.end(), lower.begin(),
                  [](unsigned char c) { return char(std::tolower(c)); });
   if (lower.find("</script") != std::string::npos || lower.find("<!--") != std::string::npos) {
      why = "it holds '</script' or '<!--', which cannot be inlined";
      return {};
   }
   return s;
}

void append_numbers(std::string &out, const std::vector<double> &v, int decimals) {
   out += '[';
   for (std::size_t i = 0; i < v.size(); ++i)
      out += fmt::format("{}{:.{}f}", i ? "," : "", std::isfinite(v[i]) ? v[i] : 0.0, decimals);
   out += ']';
}

// A JSON string that cannot close the <script> it sits in.
std::string json_string(const std::string &s) {
   std::string out;
   for (char c : nlohmann::json(s).dump())
      out += c == '<' ? std::string("\\u003c") : std::string(1, c);
   return out;
}

const char *const view3d_script = R"JS(
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('view3d-data').textContent);
  var canvas = document.getElementById('view3d-canvas');
  var slider = document.getElementById('view3d-phase');
  var readout = document.getElementById('view3d-at');
  var note = document.getElementById('view3d-note');
  var probe = document.createElement('canvas');
  if (!window.THREE || !(probe.getContext('webgl') || probe.getContext('experimental-webgl'))) {
    note.textContent = 'This browser offers no WebGL: the 3-D view cannot be drawn.';
    note.className = 'view3d-missing';
    return;
  }
  var palette = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2',
                 '#7f7f7f', '#bcbd22', '#17becf'];
  var colour = function (i) { return new THREE.Color(palette[i % palette.length]); };
  var renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(1);
  renderer.setSize(canvas.width, canvas.height, false);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  scene.add(new THREE.AmbientLight(0xffffff, 0.6));
  var sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(1, -2, 3);
  scene.add(sun);

  // Everything drawn, to frame the camera.
  var box = new THREE.Box3();
  var grow = function (flat) {
    for (var i = 0; i + 2 < flat.length; i += 3) box.expandByPoint(new THREE.Vector3(flat[i], flat[i + 1], flat[i + 2]));
  };
  data.frames.forEach(grow);
  data.paths.forEach(function (p) { grow(p.run); p.demonstrations.forEach(grow); });
  data.points.forEach(function (p) { grow(p.at); });
  var centre = box.getCenter(new THREE.Vector3());
  var size = Math.max(box.getSize(new THREE.Vector3()).length(), 1e-3);

  var grid = new THREE.GridHelper(2 * size, 20, 0xbbbbbb, 0xe6e6e6);
  grid.rotation.x = Math.PI / 2; // the base's x–y plane, z up
  grid.position.set(centre.x, centre.y, box.min.z);
  scene.add(grid);
  scene.add(new THREE.AxesHelper(0.15 * size));

  var line = function (flat, c, dashed) {
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(flat, 3));
    var m = dashed ? new THREE.LineDashedMaterial({color: c, dashSize: 0.02 * size, gapSize: 0.012 * size})
                   : new THREE.LineBasicMaterial({color: c});
    var l = new THREE.Line(g, m);
    if (dashed) l.computeLineDistances();
    scene.add(l);
    return l;
  };
  var radius = 0.008 * size;
  var sphere = function (r, c) {
    var s = new THREE.Mesh(new THREE.SphereGeometry(r, 16, 12), new THREE.MeshLambertMaterial({color: c}));
    scene.add(s);
    return s;
  };
  var cursors = data.paths.map(function (p) {
    p.demonstrations.forEach(function (d, i) { line(d, colour(1 + i), true); });
    line(p.run, colour(0), false);
    return sphere(1.6 * radius, colour(0));
  });
  data.points.forEach(function (p) { sphere(1.3 * radius, 0xd62728).position.set(p.at[0], p.at[1], p.at[2]); });

  // The robot: a cylinder between consecutive joint frames of each chain, a ball at each frame.
  var unit = new THREE.CylinderGeometry(radius, radius, 1, 12);
  var linkMaterial = new THREE.MeshLambertMaterial({color: 0x5a6b7d});
  var links = [], joints = [], seen = {};
  data.links.forEach(function (chain) {
    chain.forEach(function (f, i) {
      if (i > 0) {
        var mesh = new THREE.Mesh(unit, linkMaterial);
        scene.add(mesh);
        links.push({from: chain[i - 1], to: f, mesh: mesh});
      }
      if (!seen[f]) {
        seen[f] = true;
        joints.push({frame: f, mesh: sphere(1.5 * radius, f === 0 ? 0x222222 : 0x8899aa)});
      }
    });
  });

  var camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, size / 200, size * 50);
  camera.up.set(0, 0, 1);
  var orbit = {azimuth: -1.0, elevation: 0.45, distance: 1.7 * size};
  var draw = function () {
    var c = Math.cos(orbit.elevation);
    camera.position.set(centre.x + orbit.distance * c * Math.cos(orbit.azimuth),
                        centre.y + orbit.distance * c * Math.sin(orbit.azimuth),
                        centre.z + orbit.distance * Math.sin(orbit.elevation));
    camera.lookAt(centre);
    renderer.render(scene, camera);
  };
  var Y = new THREE.Vector3(0, 1, 0);
  var frame = function (k, f) {
    var p = data.frames[k];
    return new THREE.Vector3(p[3 * f], p[3 * f + 1], p[3 * f + 2]);
  };
  var current = 0;
  var show = function (k) {
    current = k;
    links.forEach(function (l) {
      var a = frame(k, l.from), b = frame(k, l.to), d = b.clone().sub(a), length = d.length();
      l.mesh.visible = length > 1e-6;
      if (!l.mesh.visible) return;
      l.mesh.position.copy(a).add(b).multiplyScalar(0.5);
      l.mesh.quaternion.setFromUnitVectors(Y, d.divideScalar(length));
      l.mesh.scale.set(1, length, 1);
    });
    joints.forEach(function (j) { j.mesh.position.copy(frame(k, j.frame)); });
    data.paths.forEach(function (p, i) { cursors[i].position.set(p.run[3 * k], p.run[3 * k + 1], p.run[3 * k + 2]); });
    readout.textContent = 'step ' + data.steps[k] + ' · t = ' + data.time[k].toFixed(2) + ' s · s = ' +
                          data.phase[k].toFixed(3);
    draw();
  };
  slider.addEventListener('input', function () { show(Number(slider.value)); });

  // Orbit: drag with the mouse; zoom: the wheel.
  var drag = null;
  canvas.addEventListener('mousedown', function (e) { drag = {x: e.clientX, y: e.clientY}; e.preventDefault(); });
  window.addEventListener('mousemove', function (e) {
    if (!drag) return;
    orbit.azimuth -= 0.01 * (e.clientX - drag.x);
    orbit.elevation = Math.max(-1.5, Math.min(1.5, orbit.elevation + 0.01 * (e.clientY - drag.y)));
    drag = {x: e.clientX, y: e.clientY};
    draw();
  });
  window.addEventListener('mouseup', function () { drag = null; });
  canvas.addEventListener('wheel', function (e) {
    orbit.distance *= Math.exp(0.001 * e.deltaY);
    e.preventDefault();
    draw();
  }, {passive: false});

  show(Number(slider.value));
  // For scripts (tests/report): the scene, the joint frames drawn and their distance to a sample's.
  window.segueView = {
    renderer: renderer, scene: scene, camera: camera, data: data, show: show,
    pose: function () {
      var out = [];
      joints.forEach(function (j) { out.push(j.mesh.position.x, j.mesh.position.y, j.mesh.position.z); });
      return out;
    },
    poseError: function (k) {
      var worst = 0;
      joints.forEach(function (j) { worst = Math.max(worst, j.mesh.position.distanceTo(frame(k, j.frame))); });
      return worst;
    }
  };
})();
)JS";

// The robot in 3-D (URDF robots, positions in R³): the joint frames of every sample by the robot
// model's forward kinematics of the run's q, the run's and the demonstrations' paths of every 3-D
// position quantity, the check points; three.js inline, a phase slider, our own orbit by mouse.
std::string view3d_section(const Inputs &in) {
   if (in.robot->workspace_dim() != 3 || in.run.rows.rows() == 0)
      return {};
   std::string       out = "<h2>The robot in 3-D</h2>\n";
   const std::string three_path = three_js_path();
   std::string       why;
   const std::string three = read_script(three_path, why);
   if (three.empty())
      return out + fmt::format("<p class=\"view3d-missing\">The 3-D view is omitted: three.js "
                               "<code>{}</code>: {} (Debian: <code>apt-get install "
                               "libjs-three</code>).</p>\n",
                               escape_html(three_path), escape_html(why.empty() ? "empty" : why));

   // The links: each chain's frames base to tip; another spatial model: its frames in order.
   std::vector<std::vector<int>> chains;
   if (const auto *urdf = dynamic_cast<const robot::UrdfChain *>(in.robot.get())) {
      for (int c = 0; c < urdf->chain_count(); ++c)
         chains.push_back(urdf->chain_frames(c));
   } else {
      chains.emplace_back();
      for (int f = 0; f < int(in.robot->frame_names().size()); ++f)
         chains.back().push_back(f);
   }
   const int frames = int(in.robot->frame_names().size()); // with the aliases, which quantities use

   const auto                      &joint_names = in.robot->joint_names();
   const long                       steps = in.run.rows.rows();
   std::vector<std::vector<double>> q;
   for (const auto &name : joint_names)
      q.push_back(column(in.run, "q_" + name));
   auto            cache = in.robot->make_cache();
   Eigen::VectorXd qk(in.robot->dof()), p(3);
   std::string     data = "{\"frames\":[";
   for (long k = 0; k < steps; ++k) {
      for (std::size_t j = 0; j < q.size(); ++j)
         qk[Eigen::Index(j)] = q[j][std::size_t(k)];
      in.robot->forward(qk, *cache);
      std::vector<double> xyz;
      for (int f = 0; f < frames; ++f) {
         in.robot->frame_position(*cache, f, p);
         xyz.insert(xyz.end(), {p[0], p[1], p[2]});
      }
      if (k)
         data += ',';
      append_numbers(data, xyz, 5);
   }
   data += "],\"links\":[";
   for (std::size_t c = 0; c < chains.size(); ++c)
      data += fmt::format("{}[{}]", c ? "," : "", fmt::join(chains[c], ","));
   data += "],\"names\":[";
   for (int f = 0; f < frames; ++f)
      data += (f ? "," : "") + json_string(in.robot->frame_names()[std::size_t(f)]);
   data += "],\"paths\":[";
   std::string points = "[";
   int         paths = 0;
   for (const auto &entry : in.manifest.quantities) {
      if (!entry.robot.contains("position") || !entry.robot["position"].is_string() ||
          entry.spec.dim != 3)
         continue;
      const int  frame = in.robot->frame_index(entry.robot["position"].get<std::string>());
      const auto names =
          run_columns(in.layout.quantities[std::size_t(in.layout.quantity_index(entry.spec.name))]);
      const auto interleave = [](const task::CsvTable           &table,
                                 const std::vector<std::string> &cols) {
         std::vector<double> flat;
         const auto          x = column(table, cols[0]), y = column(table, cols[1]),
                    z = column(table, cols[2]);
         for (std::size_t k = 0; k < x.size(); ++k)
            flat.insert(flat.end(), {x[k], y[k], z[k]});
         return flat;
      };
      data += fmt::format("{}{{\"quantity\":{},\"frame\":{},\"run\":", paths++ ? "," : "",
                          json_string(entry.spec.name), frame);
      append_numbers(data, interleave(in.run, names), 5);
      data += ",\"demonstrations\":[";
      for (std::size_t d = 0; d < in.demos.size(); ++d) {
         if (d)
            data += ',';
         append_numbers(
             data, interleave(in.demos[d].table, in.demos[d].entry->columns.at(entry.spec.name)),
             5);
      }
      data += "]}";
      for (const auto &c : in.manifest.checks)
         for (const auto &point : c.parameters->points())
            if (point.quantity == entry.spec.name && point.point.size() == 3) {
               points += fmt::format("{}{{\"label\":{},\"at\":", points.size() > 1 ? "," : "",
                                     json_string(c.name));
               append_numbers(points, point.point, 5);
               points += '}';
            }
   }
   data += "],\"points\":" + points + "],\"steps\":";
   append_numbers(data, column(in.run, "step"), 0);
   data += ",\"time\":";
   append_numbers(data, column(in.run, "time"), 4);
   data += ",\"phase\":";
   append_numbers(data, column(in.run, "phase"), 4);
   data += "}";

   std::vector<LegendKey> keys{{"#5a6b7d", "robot (links between joint frames)"},
                               {color(0), "reproduced path, ball: at the slider's step"}};
   for (std::size_t d = 0; d < in.demos.size(); ++d)
      keys.push_back({color(1 + d), fmt::format("demonstration {}", d), true});
   keys.push_back({"#d62728", "check points"});
   out += fmt::format(
       "<div class=\"view3d\">\n<canvas id=\"view3d-canvas\" width=\"900\" "
       "height=\"560\"></canvas>\n"
       "<div class=\"view3d-controls\"><label for=\"view3d-phase\">step</label> "
       "<input type=\"range\" id=\"view3d-phase\" min=\"0\" max=\"{}\" step=\"1\" value=\"0\"> "
       "<output id=\"view3d-at\" for=\"view3d-phase\"></output></div>\n{}\n"
       "<p class=\"meta\" id=\"view3d-note\">Drag to orbit, wheel to zoom. The joint frames of "
       "every "
       "step: the robot model's forward kinematics of the run's joint values; {} link chain(s), {} "
       "frames; z up, the grid in the base's x–y plane.</p>\n</div>\n",
       steps - 1, legend(keys), chains.size(), frames);
   out += "<script type=\"application/json\" id=\"view3d-data\">" + data + "</script>\n";
   out +=
       "<script>/* three.js, from " + escape_html(three_path) + " */\n" + three + "\n</script>\n";
   out += "<script>" + std::string(view3d_script) + "</script>\n";
   return out;
}

std::string arm_section(const Inputs &in) {
   const auto *tree = dynamic_cast<const robot::PlanarTree *>(in.robot.get());
   if (!tree)
      return {};
   const auto                      &joints = tree->joints();
   const auto                      &names = in.robot->joint_names();
   std::vector<std::vector<double>> q;
   for (const auto &name : names)
      q.push_back(column(in.run, "q_" + name));
   const std::size_t steps = q.empty() ? 0 : q[0].size();
   if (steps == 0)
      return {};

   SvgPlot plot("arm", "arm", 660, 520);
   // Snapshots evenly spread over the run, light to dark; planar forward kinematics: each joint's
   // angle adds to its parent's, its link of `length` starts at the end of the parent's link.
   const int                snapshots = int(std::min<std::size_t>(8, steps));
   std::vector<std::size_t> at;
   for (int k = 0; k < snapshots; ++k)
      at.push_back(snapshots == 1
                       ? 0
                       : std::size_t(std::lround(double(k) * double(steps - 1) / (snapshots - 1))));
   for (int k = 0; k < snapshots; ++k) {
      const double      f = snapshots == 1 ? 1.0 : double(k) / (snapshots - 1);
      const int         shade = int(std::lround(200 - 170 * f));
      const std::string c =
          fmt::format("#{:02x}{:02x}{:02x}", shade / 2, shade / 2 + 20, std::min(255, shade + 55));
      std::vector<double> angle(joints.size()), end_x(joints.size()), end_y(joints.size());
      for (std::size_t j = 0; j < joints.size(); ++j) {
         const int    parent = tree->parent_index(int(j));
         const double base_angle = parent < 0 ? 0.0 : angle[std::size_t(parent)];
         const double x0 = parent < 0 ? 0.0 : end_x[std::size_t(parent)];
         const double y0 = parent < 0 ? 0.0 : end_y[std::size_t(parent)];
         angle[j] = base_angle + q[j][at[std::size_t(k)]];
         end_x[j] = x0 + joints[j].length * std::cos(angle[j]);
         end_y[j] = y0 + joints[j].length * std::sin(angle[j]);
         plot.segment(x0, y0, end_x[j], end_y[j], {c, 3.0, "", 0.9});
      }
   }
   std::vector<LegendKey> keys{{"#64b4ff", "first snapshot"}, {"#0f233d", "last snapshot"}};
   for (const auto &entry : in.manifest.quantities) {
      if (!entry.robot.contains("position") || entry.spec.dim != 2)
         continue;
      const auto names2 =
          run_columns(in.layout.quantities[std::size_t(in.layout.quantity_index(entry.spec.name))]);
      plot.line(column(in.run, names2[0]), column(in.run, names2[1]), {"#ff7f0e", 1.5, "", 0.9});
      keys.push_back({"#ff7f0e", entry.spec.name + " path"});
      for (const auto &[point, label] : check_points(in.manifest, entry.spec.name))
         plot.marker(point.first, point.second, "#d62728", label);
   }
   plot.marker(0.0, 0.0, "#222", "base", 4.0);
   plot.set_equal_aspect();
   plot.set_labels("x", "y");
   plot.set_title(fmt::format("{} snapshots of the arm along the run (steps {})", snapshots,
                              fmt::format("{}", fmt::join(at, ", "))));
   return "<h2>The arm along the run</h2>\n<div class=\"plots\">\n" + figure(plot, legend(keys)) +
          "</div>\n";
}

std::string joints_section(const Inputs &in) {
   std::string out = "<h2>Joint values against their limits</h2>\n<div class=\"plots\">\n";
   const auto  time = column(in.run, "time");
   const auto &names = in.robot->joint_names();
   const auto &limits = in.robot->limits();
   for (std::size_t j = 0; j < names.size(); ++j) {
      const auto q = column(in.run, "q_" + names[j]);
      SvgPlot    plot("joint", "joint-" + names[j], 240, 180);
      plot.line(time, q, {color(0), 1.8, "", 1.0});
      plot.horizontal(limits[j].lower, {"#d62728", 1.2, "4 3", 1.0});
      plot.horizontal(limits[j].upper, {"#d62728", 1.2, "4 3", 1.0});
      double margin = INFINITY;
      for (double v : q)
         margin = std::min({margin, v - limits[j].lower, limits[j].upper - v});
      plot.set_title(fmt::format("{}: margin {:.3g} rad", names[j], margin));
      plot.set_labels("time [s]", "q [rad]");
      out += figure(plot, "");
   }
   return out + "</div>\n<p class=\"meta\">Dashed red: the joint's position limits. Margin: the "
                "smallest distance to a "
                "limit over the run.</p>\n";
}

} // namespace

std::string render_report(const std::string &dir, const ReportOptions &options) {
   const Inputs in = read_inputs(dir, options);
   std::string  html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
   html += fmt::format("<title>segue report: {}</title>\n<style>{}</style>\n</head>\n<body>\n",
                       escape_html(in.manifest.name), style);
   html += header_section(in);
   html += checks_section(in);
   html += simulation_section(in);
   html += weights_section(in);
   html += quantities_section(in);
   html += time_section(in);
   html += arm_section(in);
   const std::string view3d = view3d_section(in);
   html += view3d;
   html += joints_section(in);
   html += view3d.find("<script") == std::string::npos
               ? "<p class=\"meta\">Written by <code>segue report</code>. Plots: inline SVG; no "
                 "scripts.</p>\n"
               : "<p class=\"meta\">Written by <code>segue report</code>. Plots: inline SVG; the "
                 "3-D view: three.js and its data inline, drawn with WebGL.</p>\n";
   return html + "</body>\n</html>\n";
}

std::string write_report(const std::string &dir, const ReportOptions &options) {
   const std::string path = (fs::path(dir) / "report.html").string();
   task::write_file_atomically(path, render_report(dir, options));
   return path;
}

} // namespace segue::report
