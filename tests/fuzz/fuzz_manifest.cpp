// libFuzzer target: segue::task::load_manifest on arbitrary bytes. The only acceptable failure is
// InputError (a one-line error, exit 2 in the CLI); anything else escaping is a crash.
#include "fuzz_input.hpp"

#include <segue/task/errors.hpp>
#include <segue/task/manifest.hpp>

#include <filesystem>
#include <string>

namespace {

std::string manifest_path;

} // namespace

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
   const auto folder = segue::fuzz::scratch_folder("manifest");
   // The sample's folders, so that a mutated sample manifest still finds its robot and data.
   for (const char *sub : {"robots", "data", "skills"}) {
      std::error_code ignored;
      std::filesystem::create_directory_symlink(std::filesystem::path(SEGUE_FUZZ_SAMPLE_DIR) / sub,
                                                folder / sub, ignored);
   }
   manifest_path = (folder / "manifest.json").string();
   return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
   segue::fuzz::write_input(manifest_path, data, size);
   try {
      const auto manifest = segue::task::load_manifest(manifest_path);
      (void)manifest.quantity_specs();
   } catch (const segue::task::InputError &) {
      // the documented outcome of bad input
   }
   return 0;
}
