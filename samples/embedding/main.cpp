// A 1 kHz control loop embedding Segue (docs/embedding.md): a segue::Controller made from a task
// manifest and a model file steps a simulated robot (q ← q + q̇·period) at a fixed rate, prints the
// task's quantities by name as it goes, and ends with the time per step (median, p99, max) and the
// loop's wake-up lateness.
//
// usage: control_loop MANIFEST (MODEL | --manual) [--rate HZ] [--no-sleep] [--variables FILE]
//                     [--plugin-path DIR]
// Exit 0 when the run completed, 1 when the controller stopped it (a fault), 2 on bad input,
// 3 when a plugin misbehaved.
#include <segue/controller.hpp>
#include <segue/task/errors.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Arguments {
   std::string              manifest, model;
   bool                     manual = false, sleep = true;
   double                   rate = 1000.0; // [Hz]
   segue::ControllerOptions options;
};

bool parse(int argc, char **argv, Arguments &a) {
   std::vector<std::string> positional;
   for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const bool        has_value = i + 1 < argc;
      if (arg == "--manual")
         a.manual = true;
      else if (arg == "--no-sleep")
         a.sleep = false;
      else if (arg == "--rate" && has_value)
         a.rate = std::atof(argv[++i]);
      else if (arg == "--variables" && has_value)
         a.options.variables_file = argv[++i];
      else if (arg == "--plugin-path" && has_value)
         a.options.plugin_paths.push_back(argv[++i]);
      else if (arg.starts_with("-"))
         return false;
      else
         positional.push_back(arg);
   }
   if (positional.size() != (a.manual ? 1u : 2u) || !(a.rate > 0.0))
      return false;
   a.manifest = positional[0];
   if (!a.manual)
      a.model = positional[1];
   return true;
}

// Percentile p (0..1) of the sorted samples.
double percentile(const std::vector<double> &sorted, double p) {
   if (sorted.empty())
      return 0.0;
   return sorted[std::min(sorted.size() - 1, std::size_t(p * double(sorted.size() - 1) + 0.5))];
}

void print_statistics(const char *what, std::vector<double> samples) {
   std::sort(samples.begin(), samples.end());
   std::printf("%-18s median %8.2f us   p99 %8.2f us   max %8.2f us   (%zu samples)\n", what,
               percentile(samples, 0.5), percentile(samples, 0.99),
               samples.empty() ? 0.0 : samples.back(), samples.size());
}

void print_quantities(const segue::Controller &c, const std::vector<int> &indices) {
   const auto names = c.quantity_names();
   for (const int i : indices) {
      std::printf("  %s =", names[std::size_t(i)].c_str());
      for (const double v : c.quantity(i))
         std::printf(" %.4f", v);
   }
   std::printf("\n");
}

int control_loop(const Arguments &a) {
   // Everything that allocates happens here, before the loop: plugins loaded, skills created,
   // buffers sized, names looked up.
   auto         c = a.manual ? segue::Controller::manual(a.manifest, a.options)
                             : segue::Controller(a.manifest, a.model, a.options);
   const double period = 1.0 / a.rate;
   const int    steps = int(std::ceil(c.planned_steps() * c.dt() / period)); // segue run's length
   const int    print_every = std::max(1, int(std::lround(0.5 / period)));   // every 0.5 s
   std::vector<int> shown;
   for (const auto &name : c.quantity_names())
      shown.push_back(c.quantity_index(name));
   std::vector<double> step_us, late_us;
   step_us.reserve(std::size_t(steps));
   late_us.reserve(std::size_t(steps));
   Eigen::VectorXd q = c.q0(), qdot(c.dof());
   c.reset(q);
   std::printf("%s: %d steps at %g Hz (task dt %g s), %s\n", c.name().c_str(), steps, a.rate,
               c.dt(), a.manual ? "manual sequence" : a.model.c_str());

   auto next = Clock::now();
   int  k = 0;
   for (; k < steps; ++k) {
      if (a.sleep) {
         std::this_thread::sleep_until(next);
         late_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - next).count());
      }
      // The robot's clock at the measurement: here the simulated robot's time.
      const double measured_time = k * period;
      const auto   before = Clock::now();
      const auto   status = c.step(q, measured_time, qdot);
      step_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - before).count());
      if (!status.ok()) {
         std::printf("stopped at step %d: %s\n", k, status.message);
         break;
      }
      q += period * qdot; // the simulated robot follows the command for one period
      // Printing is not real-time (stdout may block): a robot's loop would hand the values to a
      // logging thread. Here it happens twice a second, outside the timed step.
      if (k % print_every == 0) {
         std::printf("t %6.3f s  s %.3f", measured_time, c.phase());
         print_quantities(c, shown);
      }
      next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
   }

   std::printf("final:");
   print_quantities(c, shown);
   std::printf("weights:");
   for (const auto &name : c.skill_names())
      std::printf("  w_%s = %.3f", name.c_str(), c.skill_weight(name));
   std::printf("\n");
   print_statistics("step()", step_us);
   if (a.sleep) {
      print_statistics("wake-up lateness", late_us);
      const auto missed = std::count_if(late_us.begin(), late_us.end(),
                                        [&](double us) { return us > period * 1e6; });
      std::printf("periods missed     %ld of %zu (woke up more than one period late)\n",
                  long(missed), late_us.size());
   }
   return k == steps ? 0 : 1;
}

} // namespace

int main(int argc, char **argv) {
   Arguments a;
   if (!parse(argc, argv, a)) {
      std::fprintf(stderr, "usage: control_loop MANIFEST (MODEL | --manual) [--rate HZ] "
                           "[--no-sleep] [--variables FILE] [--plugin-path DIR]\n");
      return 2;
   }
#ifdef SEGUE_SAMPLE_PLUGIN_DIR
   a.options.plugin_paths.push_back(SEGUE_SAMPLE_PLUGIN_DIR); // after the user's --plugin-path
#endif
   try {
      return control_loop(a);
   } catch (const segue::task::PluginFailure &e) {
      std::fprintf(stderr, "control_loop: %s\n", e.what());
      return 3;
   } catch (const std::exception &e) { // InputError, std::invalid_argument
      std::fprintf(stderr, "control_loop: %s\n", e.what());
      return 2;
   }
}
