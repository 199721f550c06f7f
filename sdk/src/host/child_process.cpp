// Children with a time limit (child_process.hpp): moved here from the conformance runner so that
// the plugin scan and `segue check-plugin` share one implementation.
#include <segue/host/child_process.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

extern char **environ;

namespace segue::host {
namespace {

std::string last_line(const std::string &text) {
   std::size_t end = text.find_last_not_of("\r\n \t");
   if (end == std::string::npos)
      return "";
   std::size_t begin = text.find_last_of('\n', end);
   begin = begin == std::string::npos ? 0 : begin + 1;
   std::string line = text.substr(begin, end - begin + 1);
   if (line.size() > 200)
      line = line.substr(0, 200) + "...";
   return line;
}

} // namespace

// fork + exec `argv` with the result pipe on fd 3 and stdout+stderr captured; kills the whole
// process group after `timeout` seconds.
ChildOutcome run_child(const std::vector<std::string> &args, const ChildLimits &limits) {
   const std::string &preload = limits.preload;
   const double       timeout = limits.timeout_seconds;
   ChildOutcome       outcome;
   int                result_pipe[2], output_pipe[2];
   if (pipe2(result_pipe, O_CLOEXEC) != 0 || pipe2(output_pipe, O_CLOEXEC) != 0)
      throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));

   // Everything the child needs is prepared before fork (only async-signal-safe calls after).
   std::vector<char *> argv;
   for (const auto &a : args)
      argv.push_back(const_cast<char *>(a.c_str()));
   argv.push_back(nullptr);
   std::vector<std::string> env_store;
   std::string              old_preload;
   for (char **e = environ; *e != nullptr; ++e) {
      if (std::strncmp(*e, "LD_PRELOAD=", 11) == 0)
         old_preload = *e + 11;
      else
         env_store.emplace_back(*e);
   }
   if (!preload.empty())
      env_store.push_back("LD_PRELOAD=" + preload + (old_preload.empty() ? "" : ":" + old_preload));
   else if (!old_preload.empty())
      env_store.push_back("LD_PRELOAD=" + old_preload);
   std::vector<char *> envp;
   for (auto &e : env_store)
      envp.push_back(e.data());
   envp.push_back(nullptr);

   const auto  t0 = std::chrono::steady_clock::now();
   const pid_t pid = fork();
   if (pid < 0)
      throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
   if (pid == 0) {
      setpgid(0, 0);
      dup2(result_pipe[1], 3);
      dup2(output_pipe[1], 1);
      dup2(output_pipe[1], 2);
      const int devnull = open("/dev/null", O_RDONLY);
      if (devnull >= 0)
         dup2(devnull, 0);
      const rlimit no_core{0, 0};
      setrlimit(RLIMIT_CORE, &no_core);
      if (limits.address_space_bytes != 0) {
         const rlimit memory{limits.address_space_bytes, limits.address_space_bytes};
         setrlimit(RLIMIT_AS, &memory);
      }
      execve(argv[0], argv.data(), envp.data());
      _exit(127);
   }
   setpgid(pid, pid); // also in the parent, so a kill right away reaches the group
   close(result_pipe[1]);
   close(output_pipe[1]);

   std::string result_text, output_text;
   pollfd      fds[2] = {{result_pipe[0], POLLIN, 0}, {output_pipe[0], POLLIN, 0}};
   bool        open_fd[2] = {true, true};
   int         status = 0;
   rusage      usage{};
   bool        reaped = false;
   const auto  deadline = t0 + std::chrono::duration<double>(timeout);
   const auto  halfway = t0 + std::chrono::duration<double>(timeout / 2);
   std::size_t rss_halfway = 0;
   while (open_fd[0] || open_fd[1] || !reaped) {
      const auto now = std::chrono::steady_clock::now();
      if (!reaped && rss_halfway == 0 && now >= halfway)
         rss_halfway = resident_bytes(pid);
      if (now >= deadline) {
         outcome.timed_out = true;
         if (const std::size_t rss = resident_bytes(pid); rss_halfway != 0 && rss > rss_halfway)
            outcome.late_growth_bytes = rss - rss_halfway;
         kill(-pid, SIGKILL);
         kill(pid, SIGKILL);
         break;
      }
      if (!reaped && wait4(pid, &status, WNOHANG, &usage) == pid)
         reaped = true;
      if (!open_fd[0] && !open_fd[1]) {
         if (!reaped)
            usleep(2000);
         continue;
      }
      const int wait_ms = static_cast<int>(std::min<double>(
          50.0, std::chrono::duration<double, std::milli>(deadline - now).count() + 1));
      const int ready = poll(fds, 2, reaped ? 0 : wait_ms);
      if (ready < 0 && errno != EINTR)
         break;
      for (int i = 0; i < 2; ++i) {
         if (!open_fd[i] || (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0)
            continue;
         char          buffer[4096];
         const ssize_t n = read(fds[i].fd, buffer, sizeof buffer);
         if (n > 0) {
            std::string &dst = i == 0 ? result_text : output_text;
            dst.append(buffer, static_cast<std::size_t>(n));
            if (dst.size() > (1u << 20)) // a plugin printing endlessly: keep the tail
               dst.erase(0, dst.size() - (1u << 19));
         } else {
            open_fd[i] = false;
            fds[i].fd = -1;
         }
      }
      if (reaped && ready == 0) // child gone and nothing left to read right now
         break;
   }
   close(result_pipe[0]);
   close(output_pipe[0]);
   if (!reaped)
      wait4(pid, &status, 0, &usage);
   outcome.peak_rss_bytes = static_cast<std::size_t>(usage.ru_maxrss) * 1024; // KiB on Linux
   kill(-pid, SIGKILL); // grandchildren, if any
   outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
   if (!outcome.timed_out) {
      outcome.exited = WIFEXITED(status);
      outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 0;
      outcome.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
   }
   std::size_t pos = 0;
   while (pos < result_text.size()) {
      std::size_t nl = result_text.find('\n', pos);
      std::string line = result_text.substr(pos, nl == std::string::npos ? nl : nl - pos);
      auto        j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_object())
         outcome.verdict = std::move(j);
      if (nl == std::string::npos)
         break;
      pos = nl + 1;
   }
   outcome.last_output = last_line(output_text);
   return outcome;
}

std::size_t resident_bytes(pid_t pid) {
   std::FILE *f = std::fopen(("/proc/" + std::to_string(pid) + "/statm").c_str(), "r");
   if (f == nullptr)
      return 0;
   unsigned long size = 0, resident = 0;
   const int     n = std::fscanf(f, "%lu %lu", &size, &resident);
   std::fclose(f);
   return n == 2 ? resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) : 0;
}

std::string signal_text(int sig) {
   const char *name = sigabbrev_np(sig);
   const char *desc = sigdescr_np(sig);
   return std::string("SIG") + (name ? name : std::to_string(sig)) + " (" + (desc ? desc : "?") +
          ")";
}

} // namespace segue::host
