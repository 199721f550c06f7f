// The .dynsym reader against the loader's view of real files.
#include <segue/conformance/elf_exports.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

using namespace segue::conformance;

TEST_CASE("read_dynamic_info lists exports and DT_NEEDED of a plugin", "[elf]") {
   const auto info = read_dynamic_info(std::string(SEGUE_ROGUE_DIR) + "/librogue_none.so");
   CHECK(info.exported == std::vector<std::string>{"segue_entry"});
   CHECK(std::find(info.needed.begin(), info.needed.end(), "libc.so.6") != info.needed.end());
   const auto extra = read_dynamic_info(std::string(SEGUE_ROGUE_DIR) + "/librogue_extra_export.so");
   CHECK(std::find(extra.exported.begin(), extra.exported.end(), "rogue_helper_function") !=
         extra.exported.end());
}

TEST_CASE("read_dynamic_info rejects what is not an ELF64 shared object", "[elf]") {
   const std::string path =
       (std::filesystem::temp_directory_path() / "segue_conformance_not_elf.so").string();
   std::ofstream(path) << "#!/bin/sh\necho not a library\n" << std::string(100, '#') << "\n";
   CHECK_THROWS_WITH(read_dynamic_info(path), Catch::Contains("no ELF magic"));
   std::ofstream(path, std::ios::binary) << std::string("\x7f"
                                                        "ELF\x02\x01\x01",
                                                        7);
   CHECK_THROWS_WITH(read_dynamic_info(path), Catch::Contains("too small"));
   CHECK_THROWS_WITH(read_dynamic_info("/nonexistent/lib.so"), Catch::Contains("cannot open"));
}
