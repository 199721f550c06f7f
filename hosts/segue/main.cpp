// The `segue` command line tool: dispatches to the sub-commands listed in commands.hpp.
#include "commands.hpp"
#include "process_guard.hpp"
#include "task_cli.hpp"

#include <segue/files/files.hpp>
#include <segue/host/plugin_scan.hpp>
#include <segue/host/skill_info.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <signal.h>
#include <unistd.h>

namespace {

namespace host = segue::host;
using segue::cli::commands;

// Command names are C identifiers in the table; on the command line '_' is spelled '-'
// (check_plugin -> check-plugin).
std::string display_name(const char *name) {
   std::string out(name);
   for (char &c : out)
      if (c == '_')
         c = '-';
   return out;
}

std::string_view summary(const char *help) {
   const std::string_view text(help);
   return text.substr(0, text.find('\n'));
}

// Shown by `segue --help` and at the end of every command's help.
constexpr const char *global_options =
    "Every command accepts:\n"
    "  --verbose               what the host does, on stderr: the plugin search path, each\n"
    "                          library loaded or refused, the manifest and files read, stage\n"
    "                          timings (not with --quiet)\n"
    "  --allow-unsafe-plugins  load plugins from paths other users could write (refused by\n"
    "                          default, like ssh and sudo refuse unsafe paths)\n";

void print_command_help(const segue::cli::Command &command) {
   fmt::print(segue::cli::output(), "{}\n\n{}", command.help, global_options);
}

void print_usage(std::FILE *out) {
   fmt::print(out, "usage: segue <command> [options]\n\ncommands:\n");
   for (const auto &c : commands)
      fmt::print(out, "  {:<14} {}\n", display_name(c.name), summary(c.help));
   fmt::print(out, "  {:<14} {}\n", "help", "Show the help of a command: segue help <command>");
   fmt::print(out, "\n{}", global_options);
   fmt::print(out, "\nExit codes: 0 success, 1 task failed, 2 bad input, 3 plugin misbehaved.\n");
}

const segue::cli::Command *find_command(std::string_view name) {
   for (const auto &c : commands)
      if (name == display_name(c.name))
         return &c;
   return nullptr;
}

int unknown_command(std::string_view name) {
   std::vector<std::string> names;
   for (const auto &c : commands)
      names.push_back(display_name(c.name));
   names.emplace_back("help");
   const std::string suggestion = segue::host::did_you_mean(name, names);
   if (suggestion.empty())
      fmt::print(stderr, "segue: unknown command '{}'; run 'segue --help' for the list\n", name);
   else
      fmt::print(stderr, "segue: unknown command '{}'; did you mean '{}'?\n", name, suggestion);
   return 2;
}

// SIGINT/SIGTERM/SIGHUP: the temporaries of an output being written are removed, then the signal
// kills the process as it would have (exit status 128+N). Async-signal-safe: the SDK's cleanup only
// unlinks over a fixed table. A signal ignored at start (nohup, a background job) stays ignored.
extern "C" void remove_temporaries_and_die(int signal_number) {
   segue::files::remove_live_temporaries();
   ::raise(signal_number); // SA_RESETHAND restored the default action
}

void install_output_cleanup() {
   for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction previous {};
      if (::sigaction(signal_number, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN)
         continue;
      struct sigaction action {};
      action.sa_handler = remove_temporaries_and_die;
      action.sa_flags = SA_RESETHAND;
      sigemptyset(&action.sa_mask);
      ::sigaction(signal_number, &action, nullptr);
   }
   // A file-size limit (ulimit -f) fails the write with EFBIG, reported as exit 2 with the
   // temporary removed, instead of killing the process mid-write.
   ::signal(SIGXFSZ, SIG_IGN);
   // A reader that closes the pipe early (`segue plugins --json | head`) makes the CLI's writes
   // fail with EPIPE, and the command end quietly (exit_codes.cpp), rather than be killed (141).
   ::signal(SIGPIPE, SIG_IGN);
}

bool is_help_flag(const char *arg) {
   return std::strcmp(arg, "--help") == 0 || std::strcmp(arg, "-h") == 0;
}

// Every library on the search path is scanned by a child: this program again, in the hidden mode
// `segue --scan-library LIB` (docs/robustness.md), its results cached under $XDG_CACHE_HOME/segue.
// SEGUE_SCAN_TIMEOUT (seconds, default 10) bounds one scan.
void set_up_plugin_scan() {
   host::ScanOptions options;
   char              self[4096];
   const ssize_t     n = ::readlink("/proc/self/exe", self, sizeof self - 1);
   if (n <= 0)
      return; // no /proc: libraries are scanned in this process
   options.scanner = {std::string(self, static_cast<std::size_t>(n)), "--scan-library"};
   options.cache_file = host::default_scan_cache_file();
   if (const char *t = std::getenv("SEGUE_SCAN_TIMEOUT"); t != nullptr && std::atof(t) > 0)
      options.timeout_seconds = std::atof(t);
   host::set_default_scan_options(std::move(options));
}

int run_command(int argc, char **argv);

} // namespace

int main(int argc, char **argv) {
   if (argc == 3 && std::strcmp(argv[1], "--scan-library") == 0)
      return segue::host::scan_library_main(argv[2], 3);
   install_output_cleanup();
   segue::cli::guard_process();
   set_up_plugin_scan();
   return segue::cli::exit_with(run_command(argc, argv));
}

namespace {

int run_command(int argc, char **argv) {
   if (argc < 2) {
      print_usage(stderr);
      return 2;
   }
   const std::string_view name = argv[1];
   if (is_help_flag(argv[1])) {
      print_usage(segue::cli::output());
      return 0;
   }
   if (name == "help") {
      if (argc < 3) {
         print_usage(segue::cli::output());
         return 0;
      }
      const auto *command = find_command(argv[2]);
      if (command == nullptr)
         return unknown_command(argv[2]);
      print_command_help(*command);
      return 0;
   }
   const auto *command = find_command(name);
   if (command == nullptr)
      return unknown_command(name);
   for (int i = 2; i < argc; ++i)
      if (is_help_flag(argv[i])) {
         print_command_help(*command);
         return 0;
      }
   // --allow-unsafe-plugins works with every command: it is taken out here and passed on to the
   // plugin loader (and to child processes) as SEGUE_ALLOW_UNSAFE_PLUGINS=1.
   std::vector<char *> args(argv + 1, argv + argc);
   const auto          unsafe = std::find_if(args.begin(), args.end(), [](const char *a) {
      return std::strcmp(a, "--allow-unsafe-plugins") == 0;
   });
   if (unsafe != args.end()) {
      args.erase(unsafe);
      ::setenv("SEGUE_ALLOW_UNSAFE_PLUGINS", "1", 1);
   }
   // --verbose too: it switches on the host's "segue: ..." lines (task_cli.hpp).
   const auto verbose = std::find_if(
       args.begin(), args.end(), [](const char *a) { return std::strcmp(a, "--verbose") == 0; });
   if (verbose != args.end()) {
      args.erase(verbose);
      if (std::any_of(args.begin(), args.end(),
                      [](const char *a) { return std::strcmp(a, "--quiet") == 0; })) {
         fmt::print(stderr,
                    "segue {}: --quiet and --verbose exclude each other; see 'segue help {}'\n",
                    display_name(command->name), display_name(command->name));
         return 2;
      }
      segue::cli::set_verbose(true);
   }
   args.push_back(nullptr);
   return command->run(int(args.size()) - 1, args.data());
}

} // namespace
