// libFuzzer target: segue::task::read_csv (demonstrations) on arbitrary bytes, then a column
// look-up as the dataset builder does. Only InputError may escape the reader.
#include "fuzz_input.hpp"

#include <segue/task/csv_table.hpp>
#include <segue/task/errors.hpp>

#include <string>

namespace {

std::string csv_path;

} // namespace

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
   csv_path = (segue::fuzz::scratch_folder("csv") / "demo.csv").string();
   return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
   segue::fuzz::write_input(csv_path, data, size);
   try {
      const auto table = segue::task::read_csv(csv_path);
      if (table.rows.cols() != long(table.columns.size()) ||
          table.rows.rows() != long(table.lines.size()))
         __builtin_trap(); // the table contradicts itself
      (void)table.column("s");
   } catch (const segue::task::InputError &) {
      // the documented outcome of bad input
   }
   return 0;
}
