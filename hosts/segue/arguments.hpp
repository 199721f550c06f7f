// The command-line parser of every `segue` command: a table of options, each with its spellings,
// what it does with its value and the error when the value is missing. Each command keeps its own
// wording of errors (the table's texts and `error`), so what users see does not change.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace segue::cli {

struct Option {
   std::vector<std::string> names; // "-o", "--output"
   // The error text when the value is missing; "" for a flag, which takes no value.
   std::string missing;
   // Takes the value (nullptr for a flag); returns "" or the error text of a bad value.
   std::function<std::string(const char *value)> take;
};

struct CommandLine {
   std::vector<Option> options;
   // Takes an argument that is not an option; returns "" or the error text.
   std::function<std::string(const std::string &argument)> positional;
   // The error text of an argument that starts with '-' and is no option of the table.
   std::function<std::string(const std::string &argument)> unknown;
   // Prints one error line (the command's prefix and suffix around `text`).
   std::function<void(const std::string &text)> error;
};

// Parses argv[1..argc-1] (argv[0] is the command's name): options take the next argument as their
// value, whatever it looks like. Stops at the first error, which it prints with `error`; returns
// false then.
bool parse_command_line(const CommandLine &line, int argc, char **argv);

// An Option that stores its value in `target`.
Option value_option(std::vector<std::string> names, std::string missing, std::string &target);
// A flag that sets `target`.
Option flag_option(std::vector<std::string> names, bool &target);

} // namespace segue::cli
