// libFuzzer target: segue::task::load_model_file on arbitrary bytes, against the pick-and-place
// teacher task (loaded once, with the bundled plugins of the build tree). A model that loads is
// evaluated over the phase, so that a size the reader failed to check shows up under ASan, and a
// number it failed to bound as a non-finite weight.
#include "fuzz_input.hpp"

#include <segue/task/errors.hpp>
#include <segue/task/pipeline.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

namespace {

std::unique_ptr<segue::task::Task> task;
std::string                        model_path;

} // namespace

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
   try {
      task = std::make_unique<segue::task::Task>(segue::task::load_task(
          std::string(SEGUE_FUZZ_SAMPLE_DIR) + "/teacher_diagonal.json", {SEGUE_FUZZ_PLUGIN_DIR}));
   } catch (const std::exception &e) {
      std::fprintf(stderr, "fuzz_model: cannot load the teacher task: %s\n", e.what());
      std::abort();
   }
   model_path = (segue::fuzz::scratch_folder("model") / "model.json").string();
   return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
   segue::fuzz::write_input(model_path, data, size);
   std::unique_ptr<segue::weights::WeightModel> model;
   try {
      model = segue::task::load_model_file(model_path, *task);
   } catch (const segue::task::InputError &) {
      return 0; // the documented outcome of bad input
   }
   const int       n_z = task->layout.n_z;
   Eigen::MatrixXd W(n_z, n_z);
   Eigen::VectorXd w(model->n_skills());
   auto            workspace = model->make_workspace(1);
   for (double s : {0.0, 0.5, 1.0}) {
      model->evaluate(s, W, *workspace);
      model->skill_weights(s, w, *workspace);
      // The reader bounds every number (weights/json_checks.hpp): what it accepts evaluates finite.
      if (!W.allFinite() || !w.allFinite())
         std::abort();
   }
   return 0;
}
