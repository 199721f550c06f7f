// Loads a task manifest and a model file with the installed SDK, runs the task's execution and
// prints the joint values after the last step (17 significant digits), for comparison with `segue
// run`'s trajectory.csv. Usage: embed_run MANIFEST MODEL. Exit 0 when every step ran.
#include <segue/exec/run.hpp>
#include <segue/task/pipeline.hpp>
#include <segue/task/task.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char **argv) {
   if (argc != 3) {
      std::fprintf(stderr, "usage: embed_run MANIFEST MODEL\n");
      return 2;
   }
   try {
      auto        task = segue::task::load_task(argv[1], {EMBED_PLUGIN_DIR});
      const auto  model = segue::task::load_model_file(argv[2], task);
      const auto  run = segue::task::make_execution(task, *model);
      const auto &e = task.manifest.execution;
      const Eigen::Map<const Eigen::VectorXd> q0(e.q0.data(), long(e.q0.size()));
      const auto traj = segue::exec::run(*run->executor, q0, {e.steps, e.extra_steps});
      std::printf("steps %d\n", traj.completed);
      std::printf("q");
      for (long j = 0; j < traj.q.cols(); ++j)
         std::printf(" %.17g", traj.q(traj.completed, j));
      std::printf("\n");
      return traj.status.ok() ? 0 : 1;
   } catch (const std::exception &error) {
      std::fprintf(stderr, "embed_run: %s\n", error.what());
      return 2;
   }
}
