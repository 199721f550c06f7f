// The CLI's process guards (process_guard.hpp): the private stdout, the unrequested-exit guard and
// the watchdog, all reading the SDK's record of the plugin call in progress (plugin_call.hpp).
#include "process_guard.hpp"

#include <segue/host/plugin_call.hpp>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include <fcntl.h>
#include <unistd.h>

namespace segue::cli {
namespace {

std::FILE             *cli_output = stdout; // until guard_process()
int                    cli_output_fd = 1;
std::atomic<bool>      exit_requested{false};
std::atomic<long long> watchdog_limit_ns{0};
std::atomic<bool>      watchdog_started{false};

// Only write(2) from here on: these run inside exit() or beside a hung call.
void say(const std::string &text) {
   std::size_t done = 0;
   while (done < text.size()) {
      const ssize_t n = ::write(2, text.data() + done, text.size() - done);
      if (n <= 0)
         return;
      done += static_cast<std::size_t>(n);
   }
}

std::string call_text(const host::PluginCall &call) {
   return std::string("skill '") + call.skill_id + "' (in " + call.function + ")";
}

// Runs inside exit(): if main() did not ask for it, plugin code did. The command's output is not
// flushed (no partial output) and the exit code becomes 3.
void exit_guard() {
   if (exit_requested.load())
      return;
   const host::PluginCall call = host::current_plugin_call();
   if (call.skill_id != nullptr)
      say("segue: " + call_text(call) +
          " ended the process (it called exit()); nothing was written; exit 3\n");
   else
      say("segue: plugin code ended the process (exit() called outside any skill call); exit 3\n");
   ::_exit(3);
}

void watchdog() {
   using namespace std::chrono;
   while (true) {
      const long long limit = watchdog_limit_ns.load();
      std::this_thread::sleep_for(nanoseconds(std::max(limit / 4, 1000000LL)));
      const host::PluginCall call = host::current_plugin_call();
      if (call.skill_id == nullptr || exit_requested.load())
         continue;
      const bool watched =
          std::strcmp(call.function, "evaluate") == 0 || std::strcmp(call.function, "reset") == 0;
      const long long now =
          duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count();
      if (watched && now - call.started_ns > watchdog_limit_ns.load()) {
         say("segue: " + call_text(call) + " did not return within its time budget of " +
             std::to_string(watchdog_limit_ns.load() / 1000000) +
             " ms (execution.skill_time_budget_us, or 100 control periods by default) and was "
             "stopped; exit 3\n");
         ::_exit(3);
      }
   }
}

} // namespace

void guard_process() {
   const int fd = ::fcntl(1, F_DUPFD_CLOEXEC, 3);
   if (fd >= 0) {
      std::FILE *file = ::fdopen(fd, "w");
      if (file != nullptr) {
         std::fflush(stdout);
         redirect_stdout();
         cli_output = file;
         cli_output_fd = fd;
      } else {
         ::close(fd);
      }
   }
   std::atexit(exit_guard);
}

std::FILE *output() {
   return cli_output;
}

void restore_stdout_for_exec() {
   std::fflush(cli_output);
   if (cli_output_fd != 1)
      ::dup2(cli_output_fd, 1);
}

void redirect_stdout() {
   ::dup2(2, 1);
}

int exit_with(int code) {
   exit_requested.store(true);
   return code;
}

void arm_watchdog(double seconds) {
   watchdog_limit_ns.store(static_cast<long long>(seconds * 1e9));
   if (!watchdog_started.exchange(true))
      std::thread(watchdog).detach();
}

} // namespace segue::cli
