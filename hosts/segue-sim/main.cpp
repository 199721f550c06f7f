// `segue-sim MANIFEST (--model MODEL | --manual) -o DIR [--variables FILE] [--json] [--quiet]`:
// the task run with physics in the loop (docs/simulation.md). Exit codes as `segue run`: 0 every
// check passes, 1 a check failed or the run stopped (a fault, an unstable simulation), 2 bad input
// (manifest, model, an MJCF MuJoCo does not compile, overlapping bodies, an object out of reach),
// 3 a skill misbehaved.
#include "render.hpp"
#include "simulator.hpp"

#include "../segue/process_guard.hpp"
#include "../segue/task_cli.hpp"

#include <segue/files/files.hpp>
#include <segue/task/model_file.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <string_view>

#include <signal.h>

namespace {

constexpr const char *usage =
    "usage: segue-sim MANIFEST (--model MODEL | --manual) -o DIR [--variables FILE]\n"
    "                 [--plugin-path P]... [--json] [--quiet] [--no-frames]\n"
    "\n"
    "Runs the task with physics in the loop: each control step reads the joints from\n"
    "MuJoCo, calls segue::Controller and applies the joint-velocity command through\n"
    "the generated model's servos (docs/simulation.md). Writes DIR/trajectory.csv\n"
    "(measured joints), DIR/metrics.json (the checks, /simulation/checks and the\n"
    "simulation's measures), DIR/objects.csv (object poses and contacts) and\n"
    "DIR/model.xml (the generated MJCF) and DIR/frame_*.png (frames rendered\n"
    "offscreen at the phases of /simulation/render; needs a display: xvfb-run -a).\n"
    "  --no-frames    render no frames (no display needed)\n"
    "  --model-xml    print the generated MJCF on stdout and exit (no run, no -o)\n"
    "Exit 0 all checks pass, 1 a check failed or the run stopped, 2 bad input, 3 a\n"
    "skill failed.\n";

extern "C" void remove_temporaries_and_die(int signal_number) {
   segue::files::remove_live_temporaries();
   ::raise(signal_number);
}

void install_signal_handlers() {
   for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction previous {};
      if (::sigaction(signal_number, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN)
         continue;
      struct sigaction action {};
      action.sa_handler = remove_temporaries_and_die;
      action.sa_flags = SA_RESETHAND;
      ::sigemptyset(&action.sa_mask);
      ::sigaction(signal_number, &action, nullptr);
   }
   ::signal(SIGXFSZ, SIG_IGN);
}

int run(int argc, char **argv) {
   using namespace segue;
   std::vector<char *> rest(argv, argv + argc);
   const auto          take = [&](std::string_view flag) {
      const auto it = std::find_if(rest.begin(), rest.end(),
                                            [&](const char *a) { return std::string_view(a) == flag; });
      if (it == rest.end())
         return false;
      rest.erase(it);
      return true;
   };
   if (take("--help") || take("-h")) {
      fmt::print(cli::output(), "{}", usage);
      return 0;
   }
   const bool               manual = take("--manual");
   const bool               model_xml = take("--model-xml");
   const bool               no_frames = take("--no-frames");
   std::vector<std::string> allowed{"--json", "--quiet", "--plugin-path", "--variables"};
   if (!model_xml)
      allowed.emplace_back("-o");
   if (!manual && !model_xml)
      allowed.emplace_back("--model");
   const auto args = cli::parse_task_arguments(int(rest.size()), rest.data(), allowed);
   if (!args)
      return 2;
   return cli::guarded("sim", [&] {
      auto task = std::make_shared<task::Task>(cli::load_task(*args));
      if (model_xml) {
         fmt::print(cli::output(), "{}", sim::task_mjcf(*task));
         return 0;
      }
      if (!task->manifest.simulation)
         throw task::InputError(task->manifest.file +
                                ": no /simulation section: the scene and the robot's servos "
                                "are described there (docs/simulation.md)");
      files::check_output_folder(args->output, sim::simulation_folder_files);
      files::check_free_space(args->output, task::predicted_run_bytes(*task) * 2);
      std::shared_ptr<const weights::WeightModel> model;
      if (!manual)
         model = task::load_model_file(args->model, *task);
      // The frames need an OpenGL context (a display): opened before the run, so that frames the
      // manifest asks for (/simulation/render) are refused at once (exit 2, no output) without one;
      // with the default frames, the run goes on without them after a one-line warning.
      std::unique_ptr<sim::GlContext> gl;
      std::string                     frames_skipped;
      double                          context_seconds = 0.0;
      // Frames the manifest asks for (/simulation/render) cannot be skipped: exit 2.
      const auto unavailable = [&](const char *why) {
         const auto &render = task->manifest.simulation->render;
         if (render.given)
            throw task::InputError(fmt::format(
                "{}: {}: cannot render the frames asked for: {}; run under xvfb-run -a, or "
                "pass --no-frames",
                task->manifest.file, render.pointer, why));
      };
      if (no_frames) {
         frames_skipped = "--no-frames";
      } else {
         try {
            const auto start = std::chrono::steady_clock::now();
            gl = std::make_unique<sim::GlContext>();
            context_seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
         } catch (const sim::RenderUnavailable &e) {
            unavailable(e.what());
            frames_skipped = fmt::format("no display: {}", e.what());
         }
      }
      auto out = sim::simulate(task, model);
      if (gl) {
         try {
            const auto start = std::chrono::steady_clock::now();
            sim::render_frames(*gl, *task, out);
            // Wall seconds: the OpenGL window, then MuJoCo's context, the frames and their PNGs.
            out.measures["frames_seconds"] = {
                {"window", context_seconds},
                {"render",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
         } catch (const sim::RenderUnavailable &e) { // an OpenGL without offscreen buffers
            unavailable(e.what());
            frames_skipped = e.what();
            out.frames.clear();
         }
         out.states.clear();
         gl.reset();
      }
      if (!frames_skipped.empty() && !no_frames) // after the run: bad input stays one line
         fmt::print(stderr,
                    "segue-sim: warning: frames skipped ({}); run under xvfb-run -a for them, or "
                    "pass --no-frames\n",
                    frames_skipped);
      out.frames_skipped = frames_skipped;
      sim::write_simulation(args->output, *task, out);
      const int code = sim::exit_code(out);
      if (args->json) {
         fmt::print(cli::output(), "{}\n", sim::simulation_metrics(*task, out).dump());
      } else if (!args->quiet) {
         fmt::print(cli::output(), "{}: {} steps in simulation", task->manifest.name,
                    out.run.trajectory.completed);
         if (!out.run.trajectory.status.ok())
            fmt::print(cli::output(), " (stopped: {})", out.run.trajectory.message);
         fmt::print(cli::output(), "\n");
         const auto line = [&](const task::CheckOutcome &c) {
            fmt::print(cli::output(), "  {:<30} {:>12.6g}  {}\n", c.name, c.value,
                       !c.skipped.empty()       ? "skipped: " + c.skipped
                       : c.bound || c.min_bound ? (c.pass ? "pass" : "FAIL")
                                                : "");
         };
         for (const auto &c : out.run.checks)
            line(c);
         for (const auto &c : out.checks)
            line(c);
         if (out.measures["real_time_factor"].is_number())
            fmt::print(cli::output(), "  real-time factor {:.1f}\n",
                       out.measures["real_time_factor"].get<double>());
         fmt::print(
             cli::output(), "wrote {}/trajectory.csv, metrics.json, objects.csv, model.xml{}\n",
             args->output,
             out.frames.empty() ? std::string() : fmt::format(", {} frames", out.frames.size()));
      }
      for (const auto &e : out.run.trajectory.exclusions)
         fmt::print(stderr, "segue-sim: skill '{}' excluded at step {}: {}\n",
                    task->layout.skills[std::size_t(e.skill)].name, e.step, e.message.data());
      if (!out.run.trajectory.status.ok())
         fmt::print(stderr, "segue-sim: {}\n", out.run.trajectory.message);
      return code;
   });
}

} // namespace

int main(int argc, char **argv) {
   segue::cli::guard_process();
   install_signal_handlers();
   return segue::cli::exit_with(run(argc, argv));
}
