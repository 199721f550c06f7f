// Process isolation of a skill (isolation.hpp): the host's proxy instance, the child's serving
// loop, and the memory block they share.
//
// The block: a header (two futex words on cache lines of their own, the call's arguments, the
// reply's status and message), then the state (state_size doubles), then the outputs
// (output_size doubles). The host owns `request`, the child `reply`: for call n the host writes the
// arguments, stores request = n (release) and wakes the child; the child serves it, writes the
// results, stores reply = n (release) and wakes the host. Each side reads the other's data only
// after an acquire load of the other's word, and the host copies what it reads before checking it
// (a thread of the plugin's that keeps writing cannot change what the host uses).
#include <segue/host/isolation.hpp>
#include <segue/host/plugin_registry.hpp>

#include "plugin_library.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include <fcntl.h>
#include <linux/futex.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef SEGUE_SKILL_HOST_BUILD_PATH
#define SEGUE_SKILL_HOST_BUILD_PATH ""
#endif
#ifndef SEGUE_SKILL_HOST_FROM_PLUGIN_DIR
#define SEGUE_SKILL_HOST_FROM_PLUGIN_DIR "../../../libexec/segue"
#endif

namespace fs = std::filesystem;

namespace segue::host {
namespace {

enum class Op : std::uint32_t { evaluate = 1, reset = 2, destroy = 3 };

static_assert(std::atomic<std::uint32_t>::is_always_lock_free);

struct Block {
   alignas(64) std::atomic<std::uint32_t> request;
   alignas(64) std::atomic<std::uint32_t> reply;
   std::uint32_t op;
   std::int32_t  status;
   double        phase, time, dt;
   char          message[SEGUE_ERROR_MESSAGE_SIZE];
};

std::size_t block_bytes(int state_size, int output_size) {
   const std::size_t page = 4096;
   const std::size_t bytes =
       sizeof(Block) + sizeof(double) * (std::size_t(state_size) + std::size_t(output_size));
   return (bytes + page - 1) / page * page;
}

double *state_of(Block *b) {
   return reinterpret_cast<double *>(reinterpret_cast<char *>(b) + sizeof(Block));
}

long futex(std::atomic<std::uint32_t> &word, int op, std::uint32_t value, const timespec *timeout) {
   return ::syscall(SYS_futex, reinterpret_cast<std::uint32_t *>(&word), op, value, timeout,
                    nullptr, 0);
}

void wake(std::atomic<std::uint32_t> &word) {
   futex(word, FUTEX_WAKE, 1, nullptr);
}

// Writes all of `text` to the socket `fd`; false on an error.
bool write_all(int fd, const std::string &text) {
   std::size_t done = 0;
   while (done < text.size()) {
      // send, not write: a peer that is gone is EPIPE, never the caller's SIGPIPE.
      const ssize_t n = ::send(fd, text.data() + done, text.size() - done, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR)
         continue;
      if (n <= 0)
         return false;
      done += std::size_t(n);
   }
   return true;
}

// How a child ended, from its wait status: "killed by SIGABRT (Aborted)", "ended with status 0 (it
// called exit()?)". No allocation: also called on a failing evaluate.
void describe_end(int status, char *out, std::size_t size) noexcept {
   if (WIFSIGNALED(status)) {
      const char *name = ::sigabbrev_np(WTERMSIG(status));
      std::snprintf(out, size, "was killed by SIG%s (%s)", name != nullptr ? name : "?",
                    ::strsignal(WTERMSIG(status)));
   } else {
      std::snprintf(out, size, "ended with status %d (it called exit()?)",
                    WIFEXITED(status) ? WEXITSTATUS(status) : -1);
   }
}

// ------------------------------------------------------------------------------------------------
// The host's side.

class IsolatedSkill {
 public:
   segue_skill_t table{}; // what the SkillInstance calls; plugin_data points here

   IsolatedSkill(SkillInfo   info,
                 pid_t       pid,
                 int         memory_fd,
                 Block      *block,
                 std::size_t bytes,
                 double      call_timeout,
                 double      spin_seconds)
       : info_(std::move(info)), pid_(pid), memory_fd_(memory_fd), block_(block), bytes_(bytes),
         call_timeout_(call_timeout), spin_(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::duration<double>(spin_seconds))) {
      state_size_ = info_.state_size();
      output_size_ = info_.output_size();
      for (const auto &c : info_.channels)
         channels_.push_back({sizeof(segue_channel_t), c.name.c_str(), c.geometry,
                              static_cast<std::uint32_t>(c.dim), c.level});
      for (const auto &c : channels_)
         channel_pointers_.push_back(&c);
      for (const auto &k : info_.keywords)
         keywords_.push_back(k.c_str());
      keywords_.push_back(nullptr);
      descriptor_.struct_size = sizeof(segue_descriptor_t);
      descriptor_.id = info_.id.c_str();
      descriptor_.name = info_.name.c_str();
      descriptor_.version = info_.version.c_str();
      descriptor_.vendor = info_.vendor.c_str();
      descriptor_.description = info_.description.c_str();
      descriptor_.config_schema_json = info_.config_schema.c_str();
      descriptor_.channel_count = static_cast<std::uint32_t>(channels_.size());
      descriptor_.channels = channel_pointers_.data();
      descriptor_.url = info_.url.empty() ? nullptr : info_.url.c_str();
      descriptor_.keywords = keywords_.data();
      table.descriptor = &descriptor_;
      table.plugin_data = this;
      table.reset = &IsolatedSkill::reset_call;
      table.evaluate = &IsolatedSkill::evaluate_call;
      table.get_extension = &IsolatedSkill::extension_call;
      table.destroy = &IsolatedSkill::destroy_call;
   }

   IsolatedSkill(const IsolatedSkill &) = delete;
   IsolatedSkill &operator=(const IsolatedSkill &) = delete;

   ~IsolatedSkill() {
      if (!ended_)
         call(Op::destroy, 1.0, nullptr);
      reap(1.0); // also the group a killed child's plugin may have left

      ::munmap(block_, bytes_);
      ::close(memory_fd_);
   }

   const SkillInfo &info() const noexcept { return info_; }

 private:
   static IsolatedSkill *of(const segue_skill_t *self) {
      return static_cast<IsolatedSkill *>(self->plugin_data);
   }

   static segue_status_t SEGUE_ABI reset_call(const segue_skill_t *self, segue_error_t *err) {
      return of(self)->call(Op::reset, of(self)->call_timeout_, err);
   }

   static segue_status_t SEGUE_ABI evaluate_call(const segue_skill_t *self,
                                                 const segue_state_t *state,
                                                 double               phase,
                                                 double              *out,
                                                 std::uint32_t        out_size,
                                                 segue_error_t       *err) {
      IsolatedSkill &s = *of(self);
      if (state->values_size != std::uint32_t(s.state_size_) ||
          out_size != std::uint32_t(s.output_size_))
         return fail(err, SEGUE_ERR_INVALID_ARGUMENT, "wrong state or output size");
      std::memcpy(state_of(s.block_), state->values, sizeof(double) * state->values_size);
      s.block_->phase = phase;
      s.block_->time = state->time;
      s.block_->dt = state->dt;
      const segue_status_t status = s.call(Op::evaluate, s.call_timeout_, err);
      if (status == SEGUE_OK)
         std::memcpy(out, state_of(s.block_) + s.state_size_, sizeof(double) * out_size);
      return status;
   }

   static const void *SEGUE_ABI extension_call(const segue_skill_t *, const char *) {
      return nullptr; // not forwarded (isolation.hpp)
   }

   static void SEGUE_ABI destroy_call(const segue_skill_t *self) { delete of(self); }

   static segue_status_t fail(segue_error_t *err, segue_status_t code, const char *text) {
      if (err != nullptr) {
         err->code = code;
         std::snprintf(err->message, sizeof err->message, "%s", text);
      }
      return code;
   }

   // Posts `op`, sleeps until the child's reply, a timeout or the child's end. [realtime] on the
   // reply path: two futex calls, no allocation.
   segue_status_t call(Op op, double timeout_seconds, segue_error_t *err) {
      if (ended_)
         return fail(err, SEGUE_ERR_INTERNAL, end_);
      block_->op = static_cast<std::uint32_t>(op);
      const std::uint32_t n = ++sequence_;
      block_->request.store(n, std::memory_order_release);
      wake(block_->request);
      const auto start = std::chrono::steady_clock::now();
      const auto limit = std::chrono::duration<double>(timeout_seconds);
      // Watching first: a reply within spin_ costs the host no wake-up. sched_yield hands the CPU
      // to the child when both share one.
      while (block_->reply.load(std::memory_order_acquire) != n &&
             std::chrono::steady_clock::now() - start < spin_)
         ::sched_yield();
      for (;;) {
         const std::uint32_t seen = block_->reply.load(std::memory_order_acquire);
         if (seen == n)
            break;
         if (seen != n - 1) {
            stop("broke the isolation protocol (a reply it was not asked for)");
            return fail(err, SEGUE_ERR_INTERNAL, end_);
         }
         // Sleeps in slices, so that a child that died is seen within one.
         const timespec slice{0, 1000000};
         futex(block_->reply, FUTEX_WAIT, seen, &slice);
         if (block_->reply.load(std::memory_order_acquire) == n)
            break;
         if (ended_by_itself())
            return fail(err, SEGUE_ERR_INTERNAL, end_);
         if (std::chrono::steady_clock::now() - start > limit) {
            std::snprintf(
                buffer_, sizeof buffer_,
                "did not return from %s within %.3g s; its isolated process (pid %d) was stopped",
                op == Op::evaluate ? "evaluate"
                : op == Op::reset  ? "reset"
                                   : "destroy",
                timeout_seconds, static_cast<int>(pid_));
            stop(buffer_);
            return fail(err, SEGUE_ERR_INTERNAL, end_);
         }
      }
      if (op == Op::destroy)
         return SEGUE_OK;
      const std::int32_t status = block_->status; // read once
      if (status == SEGUE_OK)
         return SEGUE_OK;
      if (err != nullptr) {
         err->code = status;
         std::memcpy(err->message, block_->message, sizeof err->message);
         err->message[sizeof err->message - 1] = '\0';
      }
      return status;
   }

   // True (with end_ set) when the child has ended.
   bool ended_by_itself() {
      int         status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r < 0 && errno == ECHILD) { // reaped by someone else (SIGCHLD ignored, a reaper)
         ended_ = reaped_ = true;
         std::snprintf(end_, sizeof end_, "its isolated process (pid %d) ended (reaped elsewhere)",
                       static_cast<int>(pid_));
         return true;
      }
      if (r != pid_)
         return false;
      ended_ = reaped_ = true;
      char how[128];
      describe_end(status, how, sizeof how);
      std::snprintf(end_, sizeof end_, "its isolated process (pid %d) %s", static_cast<int>(pid_),
                    how);
      return true;
   }

   void stop(const char *why) {
      std::snprintf(end_, sizeof end_, "%s", why);
      if (!reaped_) {
         ::kill(-pid_, SIGKILL); // its process group: what the plugin started too
         ::kill(pid_, SIGKILL);
         ::waitpid(pid_, nullptr, 0);
      }
      ended_ = reaped_ = true;
   }

   // Waits up to `seconds` for the child to exit after a destroy, then kills it.
   void reap(double seconds) {
      const auto start = std::chrono::steady_clock::now();
      while (!reaped_ && ::waitpid(pid_, nullptr, WNOHANG) == 0) {
         if (std::chrono::steady_clock::now() - start > std::chrono::duration<double>(seconds)) {
            ::kill(-pid_, SIGKILL);
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
            break;
         }
         ::usleep(1000);
      }
      ended_ = true;
   }

   SkillInfo                            info_;
   segue_descriptor_t                   descriptor_{};
   std::vector<segue_channel_t>         channels_;
   std::vector<const segue_channel_t *> channel_pointers_;
   std::vector<const char *>            keywords_;
   pid_t                                pid_;
   int                                  memory_fd_;
   Block                               *block_;
   std::size_t                          bytes_;
   double                               call_timeout_;
   std::chrono::nanoseconds             spin_; // IsolationOptions::spin_seconds
   int                                  state_size_ = 0, output_size_ = 0;
   std::uint32_t                        sequence_ = 0;
   bool                                 ended_ = false;
   bool                                 reaped_ = false; // waited for (or by someone else)
   char                                 end_[SEGUE_ERROR_MESSAGE_SIZE] = {};
   char                                 buffer_[SEGUE_ERROR_MESSAGE_SIZE] = {};
};

// The child's report on `fd` (one JSON line), waiting at most `timeout` seconds; "" if the child
// closed the socket first or did not answer in time (`timed_out`).
std::string read_report(int fd, double timeout, bool &timed_out) {
   std::string text;
   const auto  start = std::chrono::steady_clock::now();
   char        chunk[4096];
   timed_out = false;
   for (;;) {
      const double left =
          timeout - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (left <= 0) {
         timed_out = true;
         return "";
      }
      pollfd    p{fd, POLLIN, 0};
      const int r = ::poll(&p, 1, static_cast<int>(std::min(left * 1000.0, 1e9)) + 1);
      if (r < 0 && errno == EINTR)
         continue;
      if (r <= 0)
         continue;
      const ssize_t n = ::read(fd, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR)
         continue;
      if (n <= 0)
         return text.find('\n') == std::string::npos ? "" : text;
      text.append(chunk, std::size_t(n));
      if (text.size() > (std::size_t{16} << 20))
         return "";
      if (text.find('\n') != std::string::npos)
         return text;
   }
}

// How the child ended, after it closed the socket without a report.
std::string how_it_ended(pid_t pid) {
   int status = 0;
   for (int i = 0; i < 1000 && ::waitpid(pid, &status, WNOHANG) == 0; ++i)
      ::usleep(1000);
   if (::waitpid(pid, &status, WNOHANG) == 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
   }
   if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
      return "could not execute the skill host"; // execv failed (or a plugin called exit(127))
   char how[128];
   describe_end(status, how, sizeof how);
   return how;
}

} // namespace

std::string find_skill_host() {
   std::error_code ec;
   if (const char *env = std::getenv("SEGUE_SKILL_HOST"); env != nullptr && *env != '\0')
      return fs::is_regular_file(env, ec) ? fs::absolute(env).string() : "";
   std::vector<fs::path> candidates;
   if (const fs::path plugins = installed_plugin_dir(); !plugins.empty())
      candidates.push_back(plugins / SEGUE_SKILL_HOST_FROM_PLUGIN_DIR / "segue-skill-host");
   if (const fs::path self = fs::read_symlink("/proc/self/exe", ec); !ec)
      candidates.push_back(self.parent_path() / "segue-skill-host");
   if (*SEGUE_SKILL_HOST_BUILD_PATH != '\0')
      candidates.emplace_back(SEGUE_SKILL_HOST_BUILD_PATH);
   for (const auto &c : candidates)
      if (fs::is_regular_file(c, ec))
         return fs::weakly_canonical(c, ec).string();
   return "";
}

std::unique_ptr<SkillInstance> PluginRegistry::create_isolated(
    std::string_view id, const std::string &config_json, const IsolationOptions &options) const {
   const SkillInfo *factory_info = find(id);
   if (factory_info == nullptr)
      throw SkillNotFoundError(not_found_message(id));
   const std::string program = options.skill_host.empty() ? find_skill_host() : options.skill_host;
   if (program.empty())
      throw PluginError(fmt::format("{}: cannot isolate it: the program segue-skill-host was not "
                                    "found (set SEGUE_SKILL_HOST)",
                                    factory_info->id));
   const std::string &library = factory_info->library_path;
   const std::string  id_string(id);

   int sockets[2];
   if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sockets) != 0)
      throw PluginError(fmt::format("{}: socketpair: {}", id_string, std::strerror(errno)));
   const int memory_fd = ::memfd_create("segue-skill", MFD_CLOEXEC | MFD_ALLOW_SEALING);
   if (memory_fd < 0) {
      ::close(sockets[0]);
      ::close(sockets[1]);
      throw PluginError(fmt::format("{}: memfd_create: {}", id_string, std::strerror(errno)));
   }
   // Everything the child needs is prepared before fork (only async-signal-safe calls after).
   const std::string   host_pid = std::to_string(::getpid());
   std::vector<char *> argv{
       const_cast<char *>(program.c_str()), const_cast<char *>(library.c_str()),
       const_cast<char *>(id_string.c_str()), const_cast<char *>(host_pid.c_str()), nullptr};
   const pid_t pid = ::fork();
   if (pid < 0) {
      ::close(sockets[0]);
      ::close(sockets[1]);
      ::close(memory_fd);
      throw PluginError(fmt::format("{}: fork: {}", id_string, std::strerror(errno)));
   }
   if (pid == 0) {
      // Its own process group, so the terminal's Ctrl-C goes to the host (which then ends it);
      // plugin output on stdout goes to the host's stderr. It ends when the host does
      // (skill_host_main watches its parent: PR_SET_PDEATHSIG would fire when the creating thread
      // ends, not the host).
      ::setpgid(0, 0);
      const rlimit no_core{0, 0}; // a crash is reported at once, not after a core dump
      ::setrlimit(RLIMIT_CORE, &no_core);
      // Copies above the standard descriptors first: the host may have started with 0-2 closed,
      // so that the socket or the memfd is one of them.
      const int  control_copy = ::fcntl(sockets[1], F_DUPFD, 10);
      const int  memory_copy = ::fcntl(memory_fd, F_DUPFD, 10);
      const int  null = ::open("/dev/null", O_RDWR);
      const bool stderr_is_ours = sockets[0] == 2 || sockets[1] == 2 || memory_fd == 2;
      if (control_copy < 0 || memory_copy < 0 || null < 0 || ::dup2(null, 0) < 0 ||
          ::dup2(stderr_is_ours ? null : 2, 1) < 0 || ::dup2(control_copy, 3) < 0 ||
          ::dup2(memory_copy, 4) < 0)
         ::_exit(127);
      ::close_range(5, ~0U, 0);
      ::execv(argv[0], argv.data());
      ::_exit(127);
   }
   ::close(sockets[1]);
   const int control = sockets[0];
   // Stops the child and frees what was made for it, before an error is thrown.
   auto give_up = [&] {
      ::kill(-pid, SIGKILL);
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
      ::close(control);
      ::close(memory_fd);
   };
   if (!write_all(control, config_json) || ::shutdown(control, SHUT_WR) != 0) {
      const std::string why = how_it_ended(pid);
      ::close(control);
      ::close(memory_fd);
      throw PluginError(fmt::format("{} ({}): isolated: its process {} before it was created",
                                    id_string, library, why));
   }
   bool              timed_out = false;
   const std::string text = read_report(control, options.create_timeout_seconds, timed_out);
   if (timed_out) {
      give_up();
      throw PluginError(fmt::format("{} ({}): isolated: not created within {:g} s (its process was "
                                    "stopped)",
                                    id_string, library, options.create_timeout_seconds));
   }
   if (text.empty()) {
      const std::string why = how_it_ended(pid);
      ::close(control);
      ::close(memory_fd);
      throw PluginError(fmt::format("{} ({}): isolated: its process {} while creating it",
                                    id_string, library, why));
   }
   SkillInfo   info;
   std::string error_kind, error_message;
   try {
      const auto report = nlohmann::json::parse(text.substr(0, text.find('\n')));
      if (report.contains("error")) {
         error_kind = report.at("error").get<std::string>();
         error_message = report.at("message").get<std::string>();
      } else {
         info = skill_from_json(report.at("skill"), library);
         if (report.at("block").get<std::size_t>() != sizeof(Block))
            error_kind = "protocol";
      }
   } catch (const nlohmann::json::exception &) {
      error_kind = "report";
   }
   if (!error_kind.empty()) {
      give_up();
      if (error_kind == "config")
         throw ConfigError(error_message);
      if (error_kind == "protocol")
         throw PluginError(
             fmt::format("{}: isolated: {} is from another build of Segue (its shared "
                         "block differs)",
                         id_string, program));
      if (error_kind == "report")
         throw PluginError(fmt::format("{} ({}): isolated: its process sent a malformed report",
                                       id_string, library));
      throw PluginError(error_message); // the child's registry named the skill and library
   }
   // The instance must honour the ABI as an in-process one must (PluginRegistry::create).
   if (const auto problems = instance_problems(info, *factory_info); !problems.empty()) {
      give_up();
      throw PluginError(fmt::format("{} ({}): created an invalid instance: {}", id_string, library,
                                    problems.front()));
   }
   const std::size_t bytes = block_bytes(info.state_size(), info.output_size());
   struct stat       st {};
   // Sealed before its size is read: the child can no longer shrink it under the host's mapping.
   if (::fcntl(memory_fd, F_ADD_SEALS, F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_SEAL) != 0 ||
       ::fstat(memory_fd, &st) != 0 || std::size_t(st.st_size) != bytes) {
      give_up();
      throw PluginError(fmt::format("{} ({}): isolated: the shared memory block has the wrong size",
                                    id_string, library));
   }
   void *memory =
       ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_POPULATE, memory_fd, 0);
   if (memory == MAP_FAILED) {
      give_up();
      throw PluginError(fmt::format("{}: mmap: {}", id_string, std::strerror(errno)));
   }
   ::close(control);
   auto proxy = std::make_unique<IsolatedSkill>(std::move(info), pid, memory_fd,
                                                static_cast<Block *>(memory), bytes,
                                                options.call_timeout_seconds, options.spin_seconds);
   if (std::string why = check_descriptor(proxy->table.descriptor, true); !why.empty())
      throw PluginError(
          fmt::format("{} ({}): created an invalid instance: {}", id_string, library, why));
   SkillInfo copy = proxy->info();
   auto      instance =
       std::unique_ptr<SkillInstance>(new SkillInstance(nullptr, &proxy->table, std::move(copy)));
   proxy.release(); // owned by the instance now: its destroy() deletes it
   return instance;
}

// ------------------------------------------------------------------------------------------------
// The child's side.

int skill_host_main(
    const char *library, const char *id, long host_pid, int control_fd, int memory_fd) {
   if (::getppid() != host_pid)
      return 3; // the host is gone already
   // Not inherited by what the plugin may start (which would hold the host's socket open).
   ::fcntl(control_fd, F_SETFD, FD_CLOEXEC);
   ::fcntl(memory_fd, F_SETFD, FD_CLOEXEC);
   std::string config;
   char        chunk[4096];
   for (;;) {
      const ssize_t n = ::read(control_fd, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR)
         continue;
      if (n < 0)
         return 2;
      if (n == 0)
         break;
      config.append(chunk, std::size_t(n));
   }
   auto report = [&](const nlohmann::json &j) {
      return write_all(control_fd,
                       j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
   };
   std::unique_ptr<PluginRegistry> registry;
   std::unique_ptr<SkillInstance>  skill;
   try {
      DiscoverOptions options;
      options.paths = {library};
      options.use_env = false;
      options.use_install_dir = false;
      options.use_build_dir = false;
      options.allow_unsafe = true; // the host applied its path policy to this library
      options.scan = ScanOptions{};
      registry = std::make_unique<PluginRegistry>(PluginRegistry::discover(options));
      if (!registry->rejected().empty()) {
         report({{"error", "plugin"}, {"message", registry->rejected().front().reason}});
         return 1;
      }
      skill = registry->create(id, config);
   } catch (const ConfigError &e) {
      report({{"error", "config"}, {"message", e.what()}});
      return 1;
   } catch (const std::exception &e) {
      report({{"error", "plugin"}, {"message", e.what()}});
      return 1;
   }
   const int   state_size = skill->info().state_size(), output_size = skill->info().output_size();
   std::size_t bytes = block_bytes(state_size, output_size);
   if (::ftruncate(memory_fd, static_cast<off_t>(bytes)) != 0)
      return 2;
   void *memory = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, memory_fd, 0);
   if (memory == MAP_FAILED)
      return 2;
   auto *block = new (memory) Block{};
   if (!report({{"skill", skill_to_json(skill->info())}, {"block", sizeof(Block)}}))
      return 2;
   ::close(control_fd);

   double       *state = state_of(block), *out = state + state_size;
   std::uint32_t served = 0;
   for (;;) {
      const std::uint32_t n = block->request.load(std::memory_order_acquire);
      if (n == served) {
         // Wakes once a second to see whether the host is still there (a new parent: it ended).
         const timespec second{1, 0};
         futex(block->request, FUTEX_WAIT, served, &second);
         if (::getppid() != host_pid)
            return 3;
         continue;
      }
      served = n;
      segue_status_t status = SEGUE_OK;
      const auto     op = static_cast<Op>(block->op);
      if (op == Op::evaluate)
         status = skill->evaluate(state, state_size, block->phase, block->time, block->dt, out,
                                  output_size);
      else if (op == Op::reset)
         status = skill->reset();
      else if (op == Op::destroy)
         skill.reset();
      else
         status = SEGUE_ERR_BAD_STATE;
      block->status = status;
      if (status != SEGUE_OK)
         std::snprintf(block->message, sizeof block->message, "%s",
                       skill ? skill->last_error() : "unknown call");
      block->reply.store(served, std::memory_order_release);
      wake(block->reply);
      if (op == Op::destroy) {
         registry.reset();
         return 0;
      }
   }
}

} // namespace segue::host
