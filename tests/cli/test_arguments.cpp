// The command-line parser of the `segue` commands (hosts/segue/arguments.cpp): options take the
// next argument whatever it looks like, and the first error is reported in the command's own words.
#include "arguments.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace segue::cli;

namespace {

struct Parsed {
   bool                     ok = false;
   std::string              output, error;
   bool                     json = false;
   std::vector<std::string> positionals;
};

Parsed parse(std::vector<std::string> words) {
   Parsed      p;
   CommandLine line;
   line.options = {value_option({"-o", "--output"}, "-o needs a path", p.output),
                   flag_option({"--json"}, p.json)};
   line.positional = [&](const std::string &a) {
      if (a == "bad")
         return std::string("bad positional");
      p.positionals.push_back(a);
      return std::string();
   };
   line.unknown = [](const std::string &a) { return "unknown option '" + a + "'"; };
   line.error = [&](const std::string &text) { p.error += text + "\n"; };
   std::vector<char *> argv;
   words.insert(words.begin(), "test");
   for (auto &w : words)
      argv.push_back(w.data());
   p.ok = parse_command_line(line, int(argv.size()), argv.data());
   return p;
}

} // namespace

TEST_CASE("options, flags and positionals in any order") {
   const Parsed p = parse({"a", "--json", "--output", "out", "b"});
   CHECK(p.ok);
   CHECK(p.json);
   CHECK(p.output == "out");
   CHECK(p.positionals == std::vector<std::string>{"a", "b"});
   CHECK(p.error.empty());
}

TEST_CASE("a value is the next argument, even one that looks like an option") {
   const Parsed p = parse({"-o", "--json"});
   CHECK(p.ok);
   CHECK(p.output == "--json");
   CHECK_FALSE(p.json);
}

TEST_CASE("the first error is reported once, in the command's words") {
   CHECK(parse({"-o"}).error == "-o needs a path\n");
   CHECK(parse({"--jsn", "bad"}).error == "unknown option '--jsn' (did you mean '--json'?)\n");
   CHECK(parse({"-"}).error == "unknown option '-'\n");
   const Parsed p = parse({"bad", "--nope"});
   CHECK_FALSE(p.ok);
   CHECK(p.error == "bad positional\n");
}
