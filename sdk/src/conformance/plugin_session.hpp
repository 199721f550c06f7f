// Child-side access to a plugin under test: load it, call it, and turn every way it can misbehave
// into a Verdict (a thrown check outcome). Used only by the checks in check_*.cpp.
#pragma once

#include <segue/abi/segue.h>
#include <segue/conformance/alloc_counter.hpp>
#include <segue/conformance/checks.hpp>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace segue::conformance::detail {

// A check's outcome; thrown to end a check early, returned when it runs to the end.
struct Verdict {
   Status      status = Status::passed;
   std::string reason;
   std::string hint; // "" = the check's default hint
};

[[noreturn]] void fail(std::string reason, std::string hint = "");
// printf into a std::string.
std::string format(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
// A string for a report line: quoted, escaped, cut to `max` characters.
std::string quote(const std::string &text, std::size_t max = 60);
std::string version_string(const segue_version_t &v);
std::string status_code_name(segue_status_t code);

// Runs `f` (a call into the plugin); an exception escaping it becomes a FAILED verdict.
template <class F> auto guarded(const char *what, F &&f) -> decltype(f()) {
   try {
      return f();
   } catch (...) {
      throw Verdict{Status::failed, std::string("an exception crossed the C ABI out of ") + what,
                    "catch every exception at the boundary (SEGUE_EXPORT_SKILLS does it for you)"};
   }
}

// dlopen(RTLD_NOW | RTLD_LOCAL) + segue_entry. Fails with the dlerror text.
class Library {
 public:
   explicit Library(const std::string &path);
   ~Library();
   Library(const Library &) = delete;
   Library             &operator=(const Library &) = delete;
   const segue_entry_t &entry() const noexcept { return *entry_; }
   const std::string   &path() const noexcept { return path_; }

 private:
   std::string          path_;
   void                *handle_ = nullptr;
   const segue_entry_t *entry_ = nullptr;
};

// An instrumented host: counts get_extension calls, carries a host_data sentinel.
struct TestHost {
   TestHost();
   segue_host_t                    host{};
   int                             calls = 0;
   static constexpr std::uintptr_t sentinel = 0xDEADCAFEu;
};

// A loaded, initialised library with its factory (the precondition of most checks).
class Session {
 public:
   explicit Session(const std::string &path);
   ~Session();
   Session(const Session &) = delete;
   Session &operator=(const Session &) = delete;

   const Library               &library() const noexcept { return library_; }
   const segue_skill_factory_t &factory() const noexcept { return *factory_; }
   uint32_t                     count() const;
   const segue_descriptor_t    *descriptor(uint32_t index) const;
   // The factory descriptor of skill `id`; fails if there is none.
   const segue_descriptor_t *find(const std::string &id) const;
   // create(); NULL on failure with `err` filled.
   const segue_skill_t *create(const char         *id,
                               const char         *config,
                               segue_error_t      *err,
                               const segue_host_t *host = nullptr) const;
   TestHost            &host() noexcept { return host_; }

 private:
   Library                      library_;
   const segue_skill_factory_t *factory_ = nullptr;
   bool                         inited_ = false;
   TestHost                     host_;
};

// Owns a skill instance; destroy() on scope exit.
class Instance {
 public:
   Instance() = default;
   explicit Instance(const segue_skill_t *p) : p_(p) {}
   Instance(Instance &&o) noexcept : p_(o.p_) { o.p_ = nullptr; }
   Instance &operator=(Instance &&o) noexcept;
   ~Instance() { reset_ptr(); }
   const segue_skill_t *get() const noexcept { return p_; }
   const segue_skill_t *operator->() const noexcept { return p_; }
   const segue_skill_t &operator*() const noexcept { return *p_; }
   explicit             operator bool() const noexcept { return p_ != nullptr; }
   void                 reset_ptr();

 private:
   const segue_skill_t *p_ = nullptr;
};

// The configs a skill declares as working: its schema's "examples", or just "{}" — or the one
// given with set_config_override (segue check-plugin --config).
std::vector<std::string> example_configs(const segue_descriptor_t &descriptor);
void                     set_config_override(std::string config);
// create() with the first example config; fails with the plugin's message.
Instance create_example(const Session &session, const segue_descriptor_t &descriptor);

// The resolved channels of an instance: what its state and output look like.
struct Layout {
   std::vector<segue_channel_t> channels;
   uint32_t                     state_size = 0;
   uint32_t                     out_size = 0;
};
Layout layout_of(const segue_skill_t &instance);
void   default_state(const Layout &layout, std::vector<double> &values);
void   random_state(const Layout &layout, std::mt19937_64 &rng, std::vector<double> &values);

// One evaluate call with a well-formed state struct.
segue_status_t evaluate(const segue_skill_t &instance,
                        const double        *values,
                        uint32_t             values_size,
                        double               phase,
                        double               time,
                        double              *out,
                        uint32_t             out_size,
                        segue_error_t       *err);

// A reproducible call sequence: states (a random walk) and phases 0 -> 1.
struct Sequence {
   std::vector<std::vector<double>> states;
   std::vector<double>              phases;
};
Sequence make_sequence(const Layout &layout, std::size_t length, std::uint64_t seed);
// Runs `sequence` from time 0 and returns every output concatenated; fails on a non-OK status.
std::vector<double> run_sequence(const segue_skill_t &instance,
                                 const Layout        &layout,
                                 const Sequence      &sequence,
                                 const char          *who);
// "" if equal bit for bit, else where they first differ.
std::string first_difference(const std::vector<double> &expected,
                             const std::vector<double> &actual,
                             const Layout              &layout,
                             const Sequence            &sequence);

} // namespace segue::conformance::detail
