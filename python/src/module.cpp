// segue._segue: the Python bindings of the SDK (docs/python.md). Every entry calls the SDK function
// the `segue` command calls (task::load_task, build_dataset, train_task, diagnose_trained,
// write_model_file, load_model_file, run_task, write_run, report::write_report, host::fit,
// PluginRegistry::to_json), so files written from Python are byte for byte the command's.
// Long calls (training, runs) release the GIL; a progress callback and Python skills take it back.
#include "convert.hpp"
#include "python_skill.hpp"

#include <segue/controller.hpp>
#include <segue/files/files.hpp>
#include <segue/host/fit.hpp>
#include <segue/host/plugin_registry.hpp>
#include <segue/host/plugin_scan.hpp>
#include <segue/report/report.hpp>
#include <segue/task/diagnostics.hpp>
#include <segue/task/errors.hpp>
#include <segue/task/json_reader.hpp>
#include <segue/task/pipeline.hpp>
#include <segue/task/recording.hpp>

#include <fmt/format.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <dlfcn.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace segue::python {
namespace {

namespace fs = std::filesystem;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// ---- where the module is: its prefix's plugins and scanner --------------------------------------

// The module's own file (dladdr on a function of it).
std::string module_file() {
   Dl_info info{};
   if (::dladdr(reinterpret_cast<const void *>(&module_file), &info) == 0 || !info.dli_fname)
      return {};
   std::error_code ec;
   const fs::path  path = fs::canonical(info.dli_fname, ec);
   return ec ? std::string() : path.string();
}

bool inside(const fs::path &file, const fs::path &folder) {
   std::error_code ec;
   const fs::path  root = fs::weakly_canonical(folder, ec);
   const auto [end, _] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
   return !ec && end == root.end();
}

// The plugins of the module's prefix (or of its build tree) instead of python3's; libraries
// scanned by that prefix's `segue --scan-library` when it is there (a library that crashes while
// being scanned cannot take the interpreter down), else in this process.
void locate_plugins() {
   const std::string file = module_file();
   if (file.empty())
      return;
   host::set_code_location({file, SEGUE_PLUGINS_FROM_MODULE});
   const fs::path cli =
       inside(file, SEGUE_BUILD_DIR)
           ? fs::path(SEGUE_BUILD_CLI)
           : (fs::path(file).parent_path() / SEGUE_CLI_FROM_MODULE).lexically_normal();
   if (::access(cli.c_str(), X_OK) == 0) {
      host::ScanOptions options;
      options.scanner = {cli.string(), "--scan-library"};
      options.cache_file = host::default_scan_cache_file();
      host::set_default_scan_options(std::move(options));
   }
}

// ---- values ------------------------------------------------------------------------------------

task::Variables variables_of(const py::object &variables) {
   task::Variables out;
   if (variables.is_none())
      return out;
   if (py::isinstance<py::str>(variables) ||
       py::isinstance(variables, py::module_::import("os").attr("PathLike")))
      return task::read_variables_file(py::str(variables));
   const nlohmann::json j = to_json(variables, "variables");
   if (!j.is_object())
      throw task::InputError("variables: expected a dict (variable name -> value) or a JSON file");
   for (auto it = j.begin(); it != j.end(); ++it)
      out[it.key()] = it.value();
   return out;
}

std::vector<std::string> paths_of(const py::object &paths) {
   std::vector<std::string> out;
   if (paths.is_none())
      return out;
   if (py::isinstance<py::str>(paths))
      return {py::str(paths)};
   for (const auto p : paths)
      out.push_back(py::str(p));
   return out;
}

std::string path_of(const py::object &path) {
   return py::str(py::module_::import("os").attr("fspath")(path));
}

// A read-only NumPy view of a column-major (Eigen) block, kept alive by `owner`.
py::array view(const double *data, long rows, long cols, long stride, py::handle owner) {
   py::array a(py::dtype::of<double>(), {rows, cols},
               {py::ssize_t(sizeof(double)), py::ssize_t(sizeof(double) * stride)}, data, owner);
   py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
   return a;
}

py::array view(const double *data, long size, py::handle owner) {
   py::array a(py::dtype::of<double>(), {size}, {py::ssize_t(sizeof(double))}, data, owner);
   py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
   return a;
}

Eigen::Map<const Eigen::VectorXd> vector_of(const Array &a, long size, const char *what) {
   if (a.ndim() != 1 || a.size() != size)
      throw std::invalid_argument(
          fmt::format("{}: expected {} values (a 1-D array), got shape {}", what, size,
                      std::string(py::str(
                          py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()))))));
   return {a.data(), size};
}

// ---- the classes -------------------------------------------------------------------------------

struct PyTask {
   std::shared_ptr<task::Task> task;
   bool                        from_file = true;
};

struct PyModel {
   std::shared_ptr<const weights::WeightModel> model;
   nlohmann::json                              file; // the model file's content
   nlohmann::json                              fingerprint;
   double                                      seconds = 0.0, final_loss = 0.0;
   int                                         epochs = 0;
   std::vector<double>                         loss_history;
   nlohmann::json                              diagnostics = nlohmann::json::object();
   std::vector<std::string>                    warnings;
};

struct PyRun {
   std::shared_ptr<task::Task> task;
   task::RunOutcome            outcome;
   int                         steps = 0; // the /execution/steps it ran with
};

// /execution/steps set for a call, restored after it.
class StepsOverride {
 public:
   StepsOverride(task::Task &t, int steps) : task_(t), saved_(t.manifest.execution.steps) {
      if (steps > 0)
         t.manifest.execution.steps = steps;
   }
   ~StepsOverride() { task_.manifest.execution.steps = saved_; }
   StepsOverride(const StepsOverride &) = delete;
   StepsOverride &operator=(const StepsOverride &) = delete;

 private:
   task::Task &task_;
   int         saved_;
};

task::TaskOptions
options_of(const py::object &variables, const py::object &skills, const py::object &plugin_paths) {
   task::TaskOptions options;
   options.plugin_paths = paths_of(plugin_paths);
   options.variables = variables_of(variables);
   if (!skills.is_none())
      for (const auto cls : skills) {
         std::string id;
         auto        factory = python_skill_factory(cls, id);
         options.in_process_skills[id] = std::move(factory);
      }
   return options;
}

PyTask load(const py::object &path,
            const py::object &variables,
            const py::object &skills,
            const py::object &plugin_paths) {
   const auto        options = options_of(variables, skills, plugin_paths);
   const std::string file = path_of(path);
   PyTask            t;
   t.task = std::make_shared<task::Task>(task::load_task(file, options));
   return t;
}

// The bound of a manifest file (task::max_json_nesting) for a dict: every walker of the document
// recurses.
void check_nesting(const nlohmann::json &value, const std::string &label, std::size_t depth = 0) {
   if (!value.is_structured())
      return;
   if (depth >= task::max_json_nesting)
      throw task::InputError(
          fmt::format("{}: nested deeper than {} levels", label, task::max_json_nesting));
   for (const auto &item : value)
      check_nesting(item, label, depth + 1);
}

PyTask from_dict(const py::object &manifest,
                 const py::object &base_dir,
                 const py::object &variables,
                 const py::object &skills,
                 const py::object &plugin_paths) {
   const auto        options = options_of(variables, skills, plugin_paths);
   const std::string folder = path_of(base_dir);
   nlohmann::json    document = to_json(manifest, "manifest");
   const std::string label = (fs::path(folder) / "<dict>").lexically_normal().string();
   check_nesting(document, label);
   PyTask t;
   t.task = std::make_shared<task::Task>(task::load_task(
       task::parse_manifest(std::move(document), label, folder, options.variables), options));
   t.from_file = false;
   return t;
}

py::dict validate(const PyTask &t) {
   task::Task &task = *t.task;
   std::size_t samples = 0;
   if (task.manifest.training) {
      py::gil_scoped_release release;
      samples = task::build_dataset(task).phase.size();
   }
   py::dict out;
   out["valid"] = true;
   out["skills"] = task.layout.skills.size();
   out["quantities"] = task.layout.quantities.size();
   out["n_z"] = task.layout.n_z;
   out["groups"] = task.layout.groups.size();
   out["samples"] = samples;
   return out;
}

PyModel train(const PyTask                &t,
              std::optional<std::uint64_t> seed,
              const py::object            &progress,
              const py::object            &checkpoint,
              int                          checkpoint_every,
              const py::object            &resume) {
   task::TrainCheckpoints checkpoints;
   if (!checkpoint.is_none()) {
      checkpoints.path = path_of(checkpoint);
      files::check_output_file(checkpoints.path);
   }
   if (checkpoint_every < 0)
      throw std::invalid_argument("train: checkpoint_every must be positive (epochs)");
   checkpoints.every = checkpoint_every;
   if (!resume.is_none())
      checkpoints.resume = path_of(resume);
   task::Task &task = *t.task;
   if (!task.manifest.training)
      throw task::InputError(
          fmt::format("{}: /training: the manifest has no training section", task.manifest.file));
   task::TrainProgress callback;
   if (!progress.is_none()) {
      // Copies of the callback made inside the training (GIL released) copy only this pointer;
      // the last owner is `callback` here, released with the GIL held.
      const auto function = std::make_shared<py::object>(progress);
      callback = [function](const char *stage, int epoch, int epochs, double loss) {
         py::gil_scoped_acquire gil;
         (*function)(stage, epoch, epochs, loss);
      };
   }
   PyModel model;
   {
      py::gil_scoped_release release;
      const auto             data = task::build_dataset(task);
      auto                   outcome = task::train_task(task, data, seed, callback, checkpoints);
      const auto             diagnostics = task::diagnose_trained(task, data, *outcome.model);
      model.model = std::move(outcome.model);
      model.file = std::move(outcome.model_file);
      model.seconds = outcome.seconds;
      model.final_loss = outcome.final_loss;
      model.epochs = outcome.epochs;
      model.loss_history = std::move(outcome.loss_history);
      model.diagnostics = diagnostics.to_json();
      model.warnings = diagnostics.warnings;
   }
   model.fingerprint = model.file["fingerprint"];
   // The callback's function object is released here, with the GIL held.
   callback = nullptr;
   return model;
}

PyModel load_model(const py::object &path, const PyTask &t) {
   const std::string file = path_of(path);
   PyModel           m;
   m.model = task::load_model_file(file, *t.task);
   m.file = task::read_json_file(file);
   m.fingerprint = m.file.value("fingerprint", nlohmann::json());
   if (m.file.contains("training") && m.file["training"].is_object())
      m.final_loss = m.file["training"].value("final_loss", 0.0);
   return m;
}

void save_model(const PyModel &m, const py::object &path) {
   const std::string file = path_of(path);
   files::check_output_file(file);
   task::write_model_file(file, m.file);
}

PyRun run(const PyTask &t, const PyModel *model, std::optional<int> steps, bool manual) {
   if (steps && *steps < 1)
      throw std::invalid_argument(fmt::format("run: steps must be positive (got {})", *steps));
   if (!model && !manual)
      throw std::invalid_argument("run: needs a model (or manual=True for the manual sequence)");
   PyRun out;
   out.task = t.task;
   {
      py::gil_scoped_release release;
      const StepsOverride    override(*t.task, steps.value_or(0));
      out.steps = t.task->manifest.execution.steps;
      out.outcome =
          manual ? task::run_task_manual(*t.task) : task::run_task(*t.task, *model->model);
   }
   return out;
}

std::string run_failure(const PyRun &r) {
   const auto &trajectory = r.outcome.trajectory;
   if (!trajectory.status.ok())
      return fmt::format("{}: stopped at step {}: {}", r.task->manifest.name, trajectory.completed,
                         trajectory.message);
   for (const auto &c : r.outcome.checks)
      if (!c.pass)
         return fmt::format("{}: check '{}' failed: {:g}", r.task->manifest.name, c.name, c.value);
   return {};
}

py::object metrics(const PyRun &r) {
   const StepsOverride override(*r.task, r.steps);
   return from_json(task::metrics_json(*r.task, r.outcome));
}

void write_run(const PyRun &r, const py::object &dir) {
   const std::string   folder = path_of(dir);
   const StepsOverride override(*r.task, r.steps);
   files::check_output_folder(folder, task::run_folder_files);
   files::check_free_space(folder, task::predicted_run_bytes(*r.task));
   py::gil_scoped_release release;
   task::write_run(folder, *r.task, r.outcome);
}

struct PyController {
   std::shared_ptr<task::Task> task;
   std::unique_ptr<Controller> controller;
};

py::object status_of(const exec::StepStatus &status, const task::Task &t) {
   py::dict d;
   d["ok"] = status.ok();
   d["fault"] = exec::to_string(status.fault);
   d["step"] = status.step;
   d["skill"] = status.skill >= 0
                    ? py::object(py::str(t.layout.skills[std::size_t(status.skill)].name))
                    : py::object(py::none());
   d["message"] = std::string(status.message ? status.message : "");
   return d;
}

// ---- segue.fit ---------------------------------------------------------------------------------

host::Demonstration demo_of(py::handle item, int width, std::size_t k) {
   py::object time, values;
   if (py::isinstance<py::dict>(item)) {
      const auto d = py::reinterpret_borrow<py::dict>(item);
      time = d.contains("time") ? d["time"] : d.contains("t") ? d["t"] : py::object(py::none());
      values = d.contains("values") ? d["values"] : py::object(py::none());
   } else if (py::len(item) == 2) {
      time = item[py::int_(0)];
      values = item[py::int_(1)];
   }
   if (time.is_none() || values.is_none())
      throw task::InputError(fmt::format("demos[{}]: expected (time, values) or {{\"time\": ..., "
                                         "\"values\": ...}}",
                                         k));
   const Array t = Array::ensure(time), v = Array::ensure(values);
   if (!t || !v)
      throw task::InputError(
          fmt::format("demos[{}]: time and values must be arrays of numbers", k));
   if (t.ndim() != 1 || !((v.ndim() == 2 && v.shape(0) == t.shape(0) && v.shape(1) == width) ||
                          (v.ndim() == 1 && width == 1 && v.shape(0) == t.shape(0))))
      throw task::InputError(
          fmt::format("demos[{}]: time has {} samples and values the shape {}; the "
                      "skill's channels need ({}, {})",
                      k, t.size(),
                      std::string(py::str(py::tuple(
                          py::cast(std::vector<py::ssize_t>(v.shape(), v.shape() + v.ndim()))))),
                      t.size(), width));
   host::Demonstration demo;
   demo.time.assign(t.data(), t.data() + t.size());
   demo.values.assign(v.data(), v.data() + v.size());
   return demo;
}

py::object fit(const std::string &plugin_id,
               const py::object  &demos,
               const py::object  &config,
               const py::object  &plugin_paths) {
   const auto           registry = host::PluginRegistry::discover(paths_of(plugin_paths));
   const nlohmann::json c = config.is_none() ? nlohmann::json::object() : to_json(config, "config");
   if (!c.is_object())
      throw task::InputError("config: expected a dict (the skill's config)");
   auto skill = registry.create(plugin_id, c.dump());
   host::require_fit(*skill);
   std::vector<host::Demonstration> list;
   std::size_t                      k = 0;
   for (const auto item : demos)
      list.push_back(demo_of(item, skill->info().state_size(), k++));
   std::string learned;
   {
      py::gil_scoped_release release;
      learned = host::fit_learned_config(registry, *skill, list);
   }
   return from_json(nlohmann::json::parse(learned));
}

// segue.demo_from_joints: `segue demo` (task::demo_from_joints); the report of --json, with
// "values" (rows × columns, the demonstration) and "output" when it was written.
py::object demo_from_joints(const PyTask     &t,
                            const py::object &recording,
                            const py::object &output,
                            const py::object &rate,
                            const py::object &cutoff,
                            int               demonstration,
                            const py::object &time_column,
                            const py::object &joint_columns,
                            const py::object &ignore) {
   task::RecordingOptions options;
   if (!rate.is_none())
      options.rate = rate.cast<double>();
   if (!cutoff.is_none())
      options.cutoff = cutoff.cast<double>();
   options.demonstration = demonstration;
   if (!time_column.is_none())
      options.time_column = time_column.cast<std::string>();
   if (!joint_columns.is_none())
      options.joint_columns = joint_columns.cast<std::map<std::string, std::string>>();
   if (!ignore.is_none())
      options.ignore = paths_of(ignore);
   const std::string   path = path_of(recording);
   const std::string   out = output.is_none() ? std::string() : path_of(output);
   task::Demonstration demo;
   {
      py::gil_scoped_release release;
      demo = task::demo_from_joints(*t.task, task::read_csv(path), options);
      if (!out.empty())
         task::write_file_atomically(out, task::demonstration_csv(demo));
   }
   auto report = task::report_json(demo);
   if (!out.empty())
      report["output"] = out;
   py::dict            result = from_json(report);
   const long          rows = demo.rows.rows(), cols = demo.rows.cols();
   py::array_t<double> values({rows, cols});
   for (long r = 0; r < rows; ++r)
      for (long c = 0; c < cols; ++c)
         values.mutable_at(r, c) = demo.rows(r, c);
   result["values"] = values;
   return result;
}

} // namespace
} // namespace segue::python

using namespace segue;
using namespace segue::python;

PYBIND11_MODULE(_segue, m) {
   m.doc() = "Segue's C++ SDK from Python (docs/python.md).";
   m.attr("__version__") = SEGUE_VERSION_STRING;
   register_exceptions(m);
   locate_plugins();

   m.def(
       "plugins",
       [](const py::object &paths) {
          const auto registry = host::PluginRegistry::discover(paths_of(paths));
          return from_json(registry.to_json());
       },
       py::arg("paths") = py::none(),
       "The skills found on the plugin search path and the libraries rejected, with reasons, as "
       "`segue plugins --json`: {'search_path': [...], 'skills': [{'id', 'name', 'version', "
       "'vendor', 'description', 'library', 'channels'}], 'rejected': [{'library', 'reason'}]}. "
       "`paths` (files or folders) are searched first. Python skills are never listed.");

   m.def("fit", &segue::python::fit, py::arg("plugin_id"), py::arg("demos"),
         py::arg("config") = py::none(), py::arg("plugin_paths") = py::none(),
         "Fits the skill `plugin_id` (a plugin with the \"segue.fit/1\" extension, e.g. segue.vmp) "
         "to demonstrations, as `segue fit`: `demos` is a list of (time, values), time (n,) "
         "strictly increasing seconds, values (n, width) with width the skill's channels' size; "
         "`config` the skill's config (a dict). Returns the learned config (a dict) that a "
         "manifest's skill entry takes as its config. Raises InputError, PluginError.");

   m.def("demo_from_joints", &segue::python::demo_from_joints, py::arg("task"),
         py::arg("recording"), py::arg("output") = py::none(), py::kw_only(),
         py::arg("rate") = py::none(), py::arg("cutoff") = py::none(), py::arg("demonstration") = 0,
         py::arg("time_column") = py::none(), py::arg("joint_columns") = py::none(),
         py::arg("ignore") = py::none(),
         "A joint recording (CSV: a time column t or time, one column per joint named JOINT or "
         "q_JOINT) made into a demonstration of `task`, as `segue demo`: forward kinematics of "
         "every quantity under the column names of /training/demonstrations/N, quaternions "
         "sign-continuous; `rate` (Hz) resamples the joints linearly, `cutoff` (Hz) low-passes "
         "them (zero-phase, forward-backward Butterworth 2); `joint_columns` {joint: column}, "
         "`ignore` columns to leave out. Writes the CSV to `output` (atomically) when given. "
         "Returns the report of `segue demo --json` (rate_hz, jitter_rms_s, gaps, warnings, "
         "columns, ...) with 'values', the demonstration as an array (rows, columns). Raises "
         "InputError.");

   py::class_<PyModel>(m, "Model",
                       "A trained weight model W(s) with its task's fingerprint: the content of a "
                       "model file (`segue train -o`).")
       .def_static("load", &segue::python::load_model, py::arg("path"), py::arg("task"),
                   "Reads a model file and checks its fingerprint against `task` (InputError "
                   "naming the first difference).")
       .def("save", &segue::python::save_model, py::arg("path"),
            "Writes the model file (atomically): byte for byte what `segue train` writes for the "
            "same task and seed.")
       .def_property_readonly(
           "type", [](const PyModel &p) { return p.model->type(); },
           "The weight model's type: diagonal, full or phase_table.")
       .def("__repr__",
            [](const PyModel &p) {
               return fmt::format("<segue.Model {} W, final loss {:.6g}>", p.model->type(),
                                  p.final_loss);
            })
       .def_property_readonly("final_loss", [](const PyModel &p) { return p.final_loss; })
       .def_property_readonly(
           "epochs", [](const PyModel &p) { return p.epochs; },
           "Epochs trained (all stages; 0 for a loaded model).")
       .def_property_readonly(
           "seconds", [](const PyModel &p) { return p.seconds; },
           "Training time (0 for a loaded model).")
       .def_property_readonly(
           "loss_history",
           [](const PyModel &p) {
              py::array_t<double> a(py::ssize_t(p.loss_history.size()));
              std::copy(p.loss_history.begin(), p.loss_history.end(), a.mutable_data());
              return a;
           },
           "The loss of each epoch, all stages (empty for a loaded model).")
       .def_property_readonly("fingerprint",
                              [](const PyModel &p) { return from_json(p.fingerprint); })
       .def_property_readonly(
           "diagnostics", [](const PyModel &p) { return from_json(p.diagnostics); },
           "The diagnosis `segue train --json` prints (replays, per-phase fit).")
       .def_property_readonly(
           "warnings", [](const PyModel &p) { return p.warnings; },
           "The diagnosis's warnings, as `segue train` prints them.")
       .def(
           "to_dict", [](const PyModel &p) { return from_json(p.file); },
           "The model file's content as a dict.")
       .def(
           "skill_weights",
           [](const PyModel &p, const py::object &phases) {
              const Array s = Array::ensure(phases);
              if (!s || s.ndim() != 1)
                 throw std::invalid_argument(
                     "skill_weights: phases must be a 1-D array of numbers");
              const auto          ws = p.model->make_workspace();
              Eigen::VectorXd     w(p.model->n_skills());
              py::array_t<double> out({s.shape(0), py::ssize_t(w.size())});
              auto                o = out.mutable_unchecked<2>();
              for (py::ssize_t i = 0; i < s.shape(0); ++i) {
                 p.model->skill_weights(s.data()[i], w, *ws);
                 for (long k = 0; k < w.size(); ++k)
                    o(i, k) = w[k];
              }
              return out;
           },
           py::arg("phases"), "w_k(s) at each phase: an array (len(phases), skills).");

   py::class_<PyRun>(m, "RunResult",
                     "A run of a task (`segue run`): its trajectory, skill weights, checks and "
                     "status. Arrays are read-only views (no copy), valid as long as they live.")
       .def_property_readonly(
           "completed", [](const PyRun &r) { return r.outcome.trajectory.completed; },
           "Steps that ran without a fault.")
       .def_property_readonly("mode", [](const PyRun &r) { return r.outcome.mode; })
       .def_property_readonly(
           "ok", [](const PyRun &r) { return r.outcome.trajectory.status.ok(); },
           "True unless the run was stopped by a fault.")
       .def_property_readonly(
           "passed", [](const PyRun &r) { return run_failure(r).empty(); },
           "True when the run was not stopped and every check passed.")
       .def_property_readonly(
           "status", [](const PyRun &r) { return status_of(r.outcome.trajectory.status, *r.task); })
       .def_property_readonly(
           "phase",
           [](py::object self) {
              const auto &r = self.cast<const PyRun &>();
              return view(r.outcome.record.phase.data(), r.outcome.record.phase.size(), self);
           },
           "The phase s of every step (steps,).")
       .def_property_readonly(
           "time",
           [](py::object self) {
              const auto &t = self.cast<const PyRun &>().outcome.trajectory.time;
              return view(t.data(), t.size(), self);
           },
           "The time of every step [s] (steps,).")
       .def_property_readonly(
           "q",
           [](py::object self) {
              const auto &q = self.cast<const PyRun &>().outcome.record.q;
              return view(q.data(), q.rows(), q.cols(), q.rows(), self);
           },
           "Joint values after every step (steps, dof).")
       .def_property_readonly(
           "qdot",
           [](py::object self) {
              const auto &q = self.cast<const PyRun &>().outcome.trajectory.qdot;
              return view(q.data(), q.rows(), q.cols(), q.rows(), self);
           },
           "Joint velocity commands of every step (steps, dof).")
       .def_property_readonly(
           "trajectory",
           [](py::object self) {
              const auto &r = self.cast<const PyRun &>();
              py::dict    out;
              const auto &qs = r.task->manifest.quantities;
              for (std::size_t i = 0; i < qs.size(); ++i) {
                 const auto &v = r.outcome.record.quantities[i];
                 out[py::str(qs[i].spec.name)] = view(v.data(), v.rows(), v.cols(), v.rows(), self);
              }
              return out;
           },
           "Each quantity (by name) after every step: an array (steps, ambient dim), the columns "
           "of trajectory.csv.")
       .def_property_readonly(
           "weights",
           [](py::object self) {
              const auto &r = self.cast<const PyRun &>();
              py::dict    out;
              const auto &w = r.outcome.record.skill_weights;
              const auto &skills = r.task->layout.skills;
              for (std::size_t k = 0; k < skills.size() && long(k) < w.cols(); ++k)
                 out[py::str(skills[k].name)] = view(w.col(long(k)).data(), w.rows(), self);
              return out;
           },
           "Each skill's weight w_k(s) (by name) at every step: an array (steps,).")
       .def_property_readonly(
           "checks", [](const PyRun &r) { return py::object(metrics(r)["checks"]); },
           "The task's checks by name: {'value', 'bound', 'pass'[, 'min', "
           "'skipped']}, as metrics.json.")
       .def_property_readonly("metrics", &segue::python::metrics,
                              "metrics.json's content as a dict.")
       .def("write", &segue::python::write_run, py::arg("dir"),
            "Writes trajectory.csv and metrics.json into the run folder `dir`, as `segue run -o "
            "DIR` (byte for byte); an existing run folder is replaced.")
       .def(
           "check",
           [](const PyRun &r) {
              if (const auto why = run_failure(r); !why.empty())
                 throw TaskFailedError(why);
           },
           "Raises TaskFailed when the run was stopped or a check failed.");

   py::class_<PyTask>(m, "Task",
                      "A task ready to train and run: its manifest read, its plugins loaded, its "
                      "skills created, its blend problem composed (`segue validate`).")
       .def_static(
           "load", &segue::python::load, py::arg("path"), py::arg("variables") = py::none(),
           py::kw_only(), py::arg("skills") = py::none(), py::arg("plugin_paths") = py::none(),
           "Loads a task manifest. `variables`: values of its /variables (a dict, or a JSON "
           "file as `--variables`); `skills`: segue.Skill subclasses the manifest may name "
           "by their id; `plugin_paths`: searched first (`--plugin-path`). Raises "
           "InputError, PluginError.")
       .def_static("from_dict", &segue::python::from_dict, py::arg("manifest"), py::arg("base_dir"),
                   py::arg("variables") = py::none(), py::kw_only(), py::arg("skills") = py::none(),
                   py::arg("plugin_paths") = py::none(),
                   "A task from a manifest given as a dict; relative paths in it are resolved in "
                   "`base_dir`, errors name '<base_dir>/<dict>'.")
       .def("validate", &segue::python::validate,
            "Everything short of training and running, as `segue validate --json`: builds the "
            "training data too. Returns {'valid', 'skills', 'quantities', 'n_z', 'groups', "
            "'samples'}.")
       .def("train", &segue::python::train, py::arg("seed") = py::none(),
            py::arg("progress") = py::none(), py::kw_only(), py::arg("checkpoint") = py::none(),
            py::arg("checkpoint_every") = 0, py::arg("resume") = py::none(),
            "Trains the manifest's weight model on its demonstrations (`segue train`), the GIL "
            "released. `seed` overrides /training/seed; `progress(stage, epoch, epochs, loss)` is "
            "called each epoch (with the GIL: keep it short). `checkpoint` (a file), "
            "`checkpoint_every` (epochs; 0: the default) and `resume` (a checkpoint to continue "
            "from) are `--checkpoint`, `--checkpoint-every` and `--resume`. Returns a Model.")
       .def("run", &segue::python::run, py::arg("model") = py::none(),
            py::arg("steps") = py::none(), py::kw_only(), py::arg("manual") = false,
            "Runs the task with the model's W(s) (`segue run`), or the manual sequence with "
            "manual=True, the GIL released; `steps` overrides /execution/steps. Returns a "
            "RunResult (never raises for failed checks: see RunResult.check()).")
       .def(
           "report",
           [](const PyTask &t, const py::object &dir, const py::object &model) {
              if (!t.from_file)
                 throw task::InputError(fmt::format("{}: report: a task made from a dict has no "
                                                    "manifest file for the report to read",
                                                    t.task->manifest.file));
              report::ReportOptions options;
              options.manifest = t.task->manifest.file;
              if (!model.is_none())
                 options.model = path_of(model);
              const std::string      folder = path_of(dir);
              py::gil_scoped_release release;
              return report::write_report(folder, options);
           },
           py::arg("dir"), py::arg("model") = py::none(),
           "Writes DIR/report.html for the run folder DIR (RunResult.write), as `segue report`; "
           "`model` the model file shown in its header. Returns the report's path.")
       .def("__repr__",
            [](const PyTask &t) {
               return fmt::format("<segue.Task '{}': {} skills, {} joints>", t.task->manifest.name,
                                  t.task->manifest.skills.size(), t.task->robot->dof());
            })
       .def_property_readonly("name", [](const PyTask &t) { return t.task->manifest.name; })
       .def_property_readonly("manifest_file",
                              [](const PyTask &t) { return t.task->manifest.file; })
       .def_property_readonly("skill_names",
                              [](const PyTask &t) {
                                 std::vector<std::string> names;
                                 for (const auto &s : t.task->manifest.skills)
                                    names.push_back(s.name);
                                 return names;
                              })
       .def_property_readonly("quantity_names",
                              [](const PyTask &t) {
                                 std::vector<std::string> names;
                                 for (const auto &q : t.task->manifest.quantities)
                                    names.push_back(q.spec.name);
                                 return names;
                              })
       .def_property_readonly("joint_names",
                              [](const PyTask &t) { return t.task->robot->joint_names(); })
       .def_property_readonly("dof", [](const PyTask &t) { return t.task->robot->dof(); })
       .def_property_readonly("dt", [](const PyTask &t) { return t.task->manifest.execution.dt; })
       .def_property_readonly("q0",
                              [](const PyTask &t) {
                                 const auto         &q0 = t.task->manifest.execution.q0;
                                 py::array_t<double> a(py::ssize_t(q0.size()));
                                 std::copy(q0.begin(), q0.end(), a.mutable_data());
                                 return a;
                              })
       .def_property_readonly("variables", [](const PyTask &t) {
          nlohmann::json j = nlohmann::json::object();
          for (const auto &[k, v] : t.task->manifest.variables)
             j[k] = v;
          return from_json(j);
       });

   py::class_<PyController>(
       m, "Controller",
       "segue::Controller from Python: a task and a model stepped from your own control loop "
       "(docs/embedding.md). step() calls the C++ step on your arrays without copying them; the "
       "command is a new array (or `out`). It keeps its task alive: a Controller may outlive the "
       "Task object it was made from. One thread at a time.")
       .def(py::init([](const PyTask &t, const PyModel &model) {
               PyController c;
               c.task = t.task;
               c.controller = std::make_unique<Controller>(t.task, model.model);
               return c;
            }),
            py::arg("task"), py::arg("model"))
       .def_static(
           "manual",
           [](const PyTask &t) {
              PyController c;
              c.task = t.task;
              c.controller = std::make_unique<Controller>(Controller::manual(t.task));
              return c;
           },
           py::arg("task"), "The task's manual sequence instead of learned weights.")
       .def(
           "reset",
           [](PyController &c, const py::object &q0) {
              if (q0.is_none())
                 return c.controller->reset();
              const Array a = Array::ensure(q0);
              if (!a)
                 throw std::invalid_argument("reset: q0 must be an array of numbers");
              c.controller->reset(vector_of(a, c.controller->dof(), "reset: q0"));
           },
           py::arg("q0") = py::none(),
           "Starts a new run from the joint state q0 (default: the manifest's /execution/q0).")
       .def(
           "step",
           [](PyController &c, const Array &q, double t, py::object out) -> py::object {
              const long dof = c.controller->dof();
              if (q.ndim() != 1 || q.shape(0) != dof)
                 throw std::invalid_argument(
                     fmt::format("step: q must hold {} values (a 1-D array)", dof));
              py::array_t<double> qdot;
              if (out.is_none()) {
                 qdot = py::array_t<double>(dof);
              } else {
                 qdot = py::reinterpret_borrow<py::array_t<double>>(out);
                 if (!py::isinstance<py::array_t<double>>(out) || qdot.ndim() != 1 ||
                     qdot.shape(0) != dof || !(qdot.flags() & py::array::c_style) ||
                     !qdot.writeable())
                    throw std::invalid_argument(fmt::format(
                        "step: out must be a writable contiguous float64 array of {} values", dof));
              }
              const Eigen::Map<const Eigen::VectorXd> qm(q.data(), dof);
              Eigen::Map<Eigen::VectorXd>             qd(qdot.mutable_data(), dof);
              c.controller->step(qm, t, qd);
              return qdot;
           },
           py::arg("q"), py::arg("t"), py::arg("out") = py::none(),
           "One control step (the C++ step, real-time): the measured joints q at your clock t [s]; "
           "returns the joint velocity command qdot (written into `out` when given, then no "
           "allocation at all). A fault never raises: qdot is zero and `status` names it.")
       .def_property_readonly(
           "status",
           [](const PyController &c) { return status_of(c.controller->status(), *c.task); })
       .def_property_readonly("ok",
                              [](const PyController &c) { return c.controller->status().ok(); })
       .def_property_readonly("phase", [](const PyController &c) { return c.controller->phase(); })
       .def_property_readonly("finished",
                              [](const PyController &c) { return c.controller->finished(); })
       .def(
           "quantity",
           [](const PyController &c, const std::string &name) {
              const auto          v = c.controller->quantity(name);
              py::array_t<double> a(v.size());
              std::copy(v.data(), v.data() + v.size(), a.mutable_data());
              return a;
           },
           py::arg("name"), "The quantity's ambient value at the last step's q.")
       .def(
           "skill_weight",
           [](const PyController &c, const std::string &name) {
              return c.controller->skill_weight(name);
           },
           py::arg("name"), "The skill's weight w_k(s) at the last step's phase.")
       .def_property_readonly("quantity_names",
                              [](const PyController &c) { return c.controller->quantity_names(); })
       .def_property_readonly("skill_names",
                              [](const PyController &c) { return c.controller->skill_names(); })
       .def_property_readonly("joint_names",
                              [](const PyController &c) { return c.controller->joint_names(); })
       .def_property_readonly("dof", [](const PyController &c) { return c.controller->dof(); })
       .def_property_readonly("dt", [](const PyController &c) { return c.controller->dt(); })
       .def_property_readonly("planned_steps",
                              [](const PyController &c) { return c.controller->planned_steps(); })
       .def_property_readonly("q0",
                              [](const PyController &c) {
                                 const Eigen::VectorXd q0 = c.controller->q0();
                                 py::array_t<double>   a(q0.size());
                                 std::copy(q0.data(), q0.data() + q0.size(), a.mutable_data());
                                 return a;
                              })
       .def_property_readonly("name", [](const PyController &c) { return c.controller->name(); });

   // The C++ step measured from C++, the reference of the Python step's overhead
   // (tests/python/bench_controller.py, docs/performance.md): the controller reset, then the rows
   // of `qs` stepped at the times `ts`, `repeats` times; the mean seconds per step of each repeat.
   m.def(
       "_bench_cpp_replay",
       [](PyController &c, const Array &qs, const Array &ts, int repeats) {
          const long dof = c.controller->dof();
          if (qs.ndim() != 2 || qs.shape(1) != dof || ts.ndim() != 1 || ts.shape(0) != qs.shape(0))
             throw std::invalid_argument("_bench_cpp_replay: qs (n, dof) and ts (n,)");
          const long          n = long(qs.shape(0));
          py::array_t<double> seconds(repeats);
          Eigen::VectorXd     qdot(dof);
          for (int r = 0; r < repeats; ++r) {
             c.controller->reset();
             const auto start = std::chrono::steady_clock::now();
             for (long i = 0; i < n; ++i)
                c.controller->step(Eigen::Map<const Eigen::VectorXd>(qs.data() + i * dof, dof),
                                   ts.data()[i], qdot);
             seconds.mutable_data()[r] =
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
                 double(n);
          }
          return seconds;
       },
       py::arg("controller"), py::arg("qs"), py::arg("ts"), py::arg("repeats"));
}
