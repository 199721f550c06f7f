// The task layer's readers and writer: strict JSON with pointers and did-you-mean, numeric CSV with
// line numbers, and the atomic file write.
#include "temp_dir.hpp"

#include <segue/task/csv_table.hpp>
#include <segue/task/errors.hpp>
#include <segue/task/json_reader.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

using Catch::Matchers::Contains;
using Catch::Matchers::Equals;
using Catch::Matchers::StartsWith;
using segue::task::InputError;
using segue::task::JsonNode;
using segue::task::test::read_all;
using segue::task::test::TempDir;

namespace {

std::string message_of(const std::function<void()> &f) {
   try {
      f();
   } catch (const InputError &e) {
      return e.what();
   }
   FAIL("no InputError thrown");
   return {};
}

} // namespace

TEST_CASE("json reader: closest_match suggests near names and nothing for far ones") {
   const std::vector<std::string> keys{"training", "execution", "checks", "weights"};
   CHECK(segue::task::closest_match("trainig", keys) == "training");
   CHECK(segue::task::closest_match("exection", keys) == "execution");
   CHECK(segue::task::closest_match("check", keys) == "checks");
   CHECK(segue::task::closest_match("robot", keys).empty());
   CHECK(segue::task::closest_match("zzzzzzzz", keys).empty());
}

TEST_CASE("json reader: an unknown key names its pointer and the closest allowed key") {
   const auto     doc = nlohmann::json::parse(R"({"execution": {"steps": 10, "dtt": 0.1}})");
   const JsonNode root(doc, "m.json");
   const auto     execution = root.at("execution");
   CHECK(execution.pointer() == "/execution");
   CHECK_THAT(message_of([&] {
                 execution.allow_only({"steps", "dt", "gain"});
              }),
              Equals("m.json: /execution/dtt: unknown key 'dtt' (did you mean 'dt'?)"));
   CHECK_THAT(message_of([&] {
                 execution.allow_only({"steps", "gain"});
              }),
              Equals("m.json: /execution/dtt: unknown key 'dtt'"));
   CHECK_NOTHROW(execution.allow_only({"steps", "dtt"}));
}

TEST_CASE("json reader: pointers escape '~' and '/' in keys (RFC 6901)") {
   const auto     doc = nlohmann::json::parse(R"({"quantities": {"arm/wrist~1": {"dim": "two"}}})");
   const JsonNode root(doc, "m.json");
   const auto     dim = root.at("quantities").at("arm/wrist~1").at("dim");
   CHECK(dim.pointer() == "/quantities/arm~1wrist~01/dim");
   // the pointer resolves back to the value it names
   CHECK(doc.at(nlohmann::json::json_pointer(dim.pointer())) == "two");
   CHECK_THAT(message_of([&] { (void)dim.as_int(); }),
              Equals("m.json: /quantities/arm~1wrist~01/dim: expected an integer, found a string"));
   CHECK_THAT(message_of([&] { root.at("quantities").allow_only({}); }),
              StartsWith("m.json: /quantities/arm~1wrist~01: unknown key"));
}

TEST_CASE("json reader: array elements, missing keys, types and the root pointer") {
   const auto doc = nlohmann::json::parse(R"({"q0": [1, 2, "x"], "n": 1.5, "b": true, "s": "y"})");
   const JsonNode root(doc, "f.json");
   CHECK_THAT(message_of([&] { (void)root.at("q0").as_numbers(); }),
              Equals("f.json: /q0/2: expected a number, found a string"));
   CHECK_THAT(message_of([&] { (void)root.at("steps"); }),
              Equals("f.json: /: missing required key 'steps'"));
   CHECK_THAT(message_of([&] { (void)root.get_int("n"); }),
              Equals("f.json: /n: expected an integer, found a number"));
   CHECK_THAT(message_of([&] { (void)root.get_bool("s"); }),
              Equals("f.json: /s: expected a boolean, found a string"));
   CHECK_THAT(message_of([&] { (void)root.at("b").as_strings(); }),
              Equals("f.json: /b: expected an array of strings, found a boolean"));
   CHECK_THAT(message_of([&] { (void)root.at("n").at("x"); }),
              Equals("f.json: /n: expected an object, found a number"));
   CHECK(root.get_int("missing", 4) == 4);
   CHECK(root.get_number("n", 0.0) == 1.5);
   CHECK(root.get_string("s") == "y");
}

TEST_CASE("json reader: a syntax error names the file and the line of the bad token") {
   TempDir dir;
   // line 4 holds the stray ']'
   const auto path =
       dir.write("bad.json", "{\n  \"a\": 1,\n  \"b\": [1, 2,\n  ],\n  \"c\": 3\n}\n");
   const auto message = message_of([&] { (void)segue::task::read_json_file(path); });
   CHECK_THAT(message, StartsWith(path + ": line 4: invalid JSON"));
   CHECK(message.find('\n') == std::string::npos);

   const auto truncated = dir.write("cut.json", "{\n  \"a\": {\n    \"b\": 1\n");
   CHECK_THAT(message_of([&] { (void)segue::task::read_json_file(truncated); }),
              StartsWith(truncated + ": line "));
   CHECK_THAT(
       message_of([&] { (void)segue::task::read_json_file((dir.path() / "none.json").string()); }),
       Contains("none.json: cannot open the file"));
}

TEST_CASE("json reader: nesting deeper than max_json_nesting is refused while parsing") {
   // 30 000 levels crashed the variable substitution (a stack overflow); the reader stops at the
   // bound, naming the innermost container's pointer.
   TempDir    dir;
   const auto depth = segue::task::max_json_nesting;
   const auto deep =
       dir.write("deep.json", "{\"a\": " + std::string(30000, '[') + std::string(30000, ']') + "}");
   const auto message = message_of([&] { (void)segue::task::read_json_file(deep); });
   CHECK_THAT(message, StartsWith(deep + ": /a/0/0/0"));
   CHECK_THAT(message, Contains("nested deeper than 128 levels"));
   CHECK(message.find('\n') == std::string::npos);
   const auto fits = dir.write("fits.json", std::string(depth, '[') + std::string(depth, ']'));
   CHECK_NOTHROW(segue::task::read_json_file(fits));
}

TEST_CASE("read_csv: reads numbers under their header, tolerating spaces, CRLF and blank lines") {
   TempDir    dir;
   const auto path = dir.write("ok.csv", "s, x ,y\r\n0,1.5,-2e-3\r\n\r\n0.5, 2 ,3\n");
   const auto table = segue::task::read_csv(path);
   CHECK(table.columns == std::vector<std::string>{"s", "x", "y"});
   REQUIRE(table.rows.rows() == 2);
   REQUIRE(table.rows.cols() == 3);
   CHECK(table.rows(0, 1) == 1.5);
   CHECK(table.rows(0, 2) == -2e-3);
   CHECK(table.rows(1, 0) == 0.5);
   CHECK(table.column("y") == 2);
   CHECK_THAT(message_of([&] { (void)table.column("xx"); }),
              Equals(path + ": column 'xx': no such column (did you mean 'x'?)"));
   CHECK_THAT(message_of([&] { (void)table.column("phase"); }),
              Equals(path + ": column 'phase': no such column"));
}

TEST_CASE("read_csv: every bad field is reported with its physical line number and column") {
   TempDir           dir;
   const std::string header = "s,x,y\n";
   SECTION("not a number") {
      const auto path = dir.write("a.csv", header + "0,1,2\n0.1,abc,2\n");
      CHECK_THAT(message_of([&] { (void)segue::task::read_csv(path); }),
                 Equals(path + ": line 3: column 'x': 'abc' is not a finite number"));
   }
   SECTION("NaN and infinity, after a blank line") {
      const auto path = dir.write("b.csv", header + "0,1,2\n\n0.1,1,nan\n");
      CHECK_THAT(message_of([&] { (void)segue::task::read_csv(path); }),
                 Equals(path + ": line 4: column 'y': 'nan' is not a finite number"));
      const auto inf = dir.write("c.csv", header + "0,inf,2\n");
      CHECK_THAT(message_of([&] { (void)segue::task::read_csv(inf); }),
                 Contains("line 2: column 'x'"));
   }
   SECTION("trailing garbage and empty fields") {
      const auto path = dir.write("d.csv", header + "0,1.0x,2\n");
      CHECK_THAT(message_of([&] { (void)segue::task::read_csv(path); }),
                 Contains("line 2: column 'x'"));
      const auto empty = dir.write("e.csv", header + "0,,2\n");
      CHECK_THAT(message_of([&] { (void)segue::task::read_csv(empty); }),
                 Contains("line 2: column 'x'"));
   }
   SECTION("wrong number of fields") {
      const auto path = dir.write("f.csv", header + "0,1,2\n0.1,1\n");
      CHECK_THAT(message_of([&] { (void)segue::task::read_csv(path); }),
                 Equals(path + ": line 3: 2 fields, the header has 3"));
   }
   SECTION("empty header name, empty file, missing file") {
      const auto path = dir.write("g.csv", "s,,y\n");
      CHECK_THAT(message_of([&] { (void)segue::task::read_csv(path); }),
                 Equals(path + ": line 1: empty column name"));
      const auto empty = dir.write("h.csv", "\n\n");
      CHECK_THAT(message_of([&] { (void)segue::task::read_csv(empty); }),
                 Equals(empty + ": the file is empty"));
      const auto none = (dir.path() / "none.csv").string();
      CHECK_THAT(message_of([&] { (void)segue::task::read_csv(none); }),
                 Equals(none + ": cannot open the file"));
   }
}

TEST_CASE("write_file_atomically: replaces the target whole and leaves no temporary file") {
   TempDir           dir;
   const auto        target = (dir.path() / "model.json").string();
   const std::string big(1 << 20, 'a');
   segue::task::write_file_atomically(target, big);
   CHECK(read_all(target) == big);
   // a shorter content replaces the longer one entirely (no stale tail, as a plain overwrite might
   // leave)
   segue::task::write_file_atomically(target, "short\n");
   CHECK(read_all(target) == "short\n");
   // rename, not rewrite in place: a reader that opened the old file still reads it complete
   std::ifstream reader(target, std::ios::binary);
   segue::task::write_file_atomically(target, big);
   const std::string old_seen{std::istreambuf_iterator<char>(reader),
                              std::istreambuf_iterator<char>()};
   CHECK(old_seen == "short\n");
   CHECK(read_all(target) == big);
   std::vector<std::string> names;
   for (const auto &entry : std::filesystem::directory_iterator(dir.path()))
      names.push_back(entry.path().filename().string());
   CHECK(names == std::vector<std::string>{"model.json"});
}

TEST_CASE("write_file_atomically: a failed write names the path and leaves nothing behind") {
   TempDir dir;
   // a missing folder is made (as `segue run -o` makes a run folder's parents)
   const auto in_new_folder = (dir.path() / "new-folder" / "model.json").string();
   segue::task::write_file_atomically(in_new_folder, "x");
   CHECK(std::filesystem::is_regular_file(in_new_folder));
   std::filesystem::remove_all(dir.path() / "new-folder");
   // a folder that cannot be made (a file is in the way) is an error naming the path
   { std::ofstream(dir.path() / "taken-file") << "keep"; }
   const auto target = (dir.path() / "taken-file" / "model.json").string();
   CHECK_THAT(message_of([&] { segue::task::write_file_atomically(target, "x"); }),
              StartsWith(target + ": cannot write: Not a directory"));
   std::filesystem::remove(dir.path() / "taken-file");
   // a folder at the path is refused before any temporary is made (segue/files/files.hpp)
   std::filesystem::create_directory(dir.path() / "taken");
   const auto onto_folder = (dir.path() / "taken").string();
   CHECK_THAT(message_of([&] { segue::task::write_file_atomically(onto_folder, "x"); }),
              StartsWith(onto_folder + ": is a directory, not a regular file"));
   std::vector<std::string> names;
   for (const auto &entry : std::filesystem::directory_iterator(dir.path()))
      names.push_back(entry.path().filename().string());
   CHECK(names == std::vector<std::string>{"taken"});
   CHECK(std::filesystem::is_empty(dir.path() / "taken"));
}
