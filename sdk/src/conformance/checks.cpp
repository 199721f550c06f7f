#include <segue/conformance/checks.hpp>

#include <array>

namespace segue::conformance {
namespace {

constexpr Scope L = Scope::library;
constexpr Scope S = Scope::skill;

// Run order matters: a check runs only if its `requires_check` passed (or warned).
constexpr std::array checks = {
    // ---- library ----
    CheckInfo{
        "exports-only-entry", L, "the library exports exactly one symbol, segue_entry (.dynsym)",
        "build with -fvisibility=hidden and the version script (segue_add_skill_plugin does both)",
        nullptr, false},
    CheckInfo{"linked-libraries", L, "DT_NEEDED names only the C/C++ runtime libraries",
              "link dependencies statically or check they exist on every target machine", nullptr,
              false},
    CheckInfo{"load-rtld-now", L, "dlopen(RTLD_NOW | RTLD_LOCAL) succeeds and segue_entry resolves",
              "`ldd -r LIB` lists what the loader cannot resolve", nullptr, false},
    CheckInfo{"entry-version", L, "segue_entry.abi_version has the host's major version",
              "rebuild the plugin against this SDK's headers", "load-rtld-now", false},
    CheckInfo{"entry-null-pointers", L, "no NULL function pointer in the entry or the factory",
              "fill every member of segue_entry_t and segue_skill_factory_t", "entry-version",
              false},
    CheckInfo{"init-deinit-refcount", L,
              "init returns true; init/deinit pairs nest; init works again after the last deinit",
              "count init calls (see SEGUE_EXPORT_SKILLS in segue/plugin.hpp)",
              "entry-null-pointers", false},
    CheckInfo{"query-nonexistent-factory", L, "get_factory returns NULL for unknown factory ids",
              "compare the id with strcmp against SEGUE_SKILL_FACTORY_ID, exactly",
              "entry-null-pointers", false},
    CheckInfo{"descriptor-fields", L,
              "descriptors are well-formed: ids unique reverse-DNS, versions parse, channels sane, "
              "schema parses, out-of-range index gives NULL",
              "see docs/abi.md, 'Descriptor'", "entry-null-pointers", false},
    CheckInfo{"create-unknown-id", L,
              "create() with an unknown or near-miss id returns NULL with SEGUE_ERR_UNSUPPORTED",
              "match the whole id with strcmp, not a prefix", "entry-null-pointers", false},
    CheckInfo{"scan-time", L, "load + init + enumerate + deinit + unload takes <= 100 ms",
              "keep static constructors and init() trivial; defer work to create()",
              "entry-null-pointers", false},
    CheckInfo{"reload", L, "50 cycles of load, init, create, destroy, deinit, unload run clean",
              "no static state that survives deinit; no threads left running after destroy",
              "entry-null-pointers", false},
    // ---- skill ----
    CheckInfo{"config-example", S,
              "create() succeeds with each config the schema declares in `examples` (or \"{}\"), "
              "and the instance has no NULL function pointer",
              "list a working config in the schema's \"examples\" array", "entry-null-pointers",
              false},
    CheckInfo{"host-usage", S, "create() does not call the host and does not touch host_data",
              "call host functions only after create() returned", "config-example", false},
    CheckInfo{"descriptor-consistency", S,
              "the instance descriptor matches the factory one, every channel resolved",
              "resolve configured channels in the constructor (Skill::resolve_channel)",
              "config-example", false},
    CheckInfo{"config-invalid", S,
              "empty, malformed, non-object and wrong-typed configs (and unknown keys when the "
              "schema forbids them) are rejected: NULL + SEGUE_ERR_INVALID_CONFIG + a message "
              "naming the key",
              "validate the config in create(); segue::config::Object does it and names the key",
              "config-example", false},
    CheckInfo{"config-fuzz", S, "random and mutated configs never crash create() or the instance",
              "reject what you cannot use instead of asserting", "config-example", false},
    CheckInfo{"query-nonexistent-extension", S, "get_extension returns NULL for unknown ids",
              "compare the id with strcmp, exactly", "config-example", false},
    CheckInfo{"evaluate-phase-sweep", S,
              "evaluate over phases 0..1 with default and random states returns SEGUE_OK and "
              "finite outputs",
              "guard divisions and normalisations; return an error code rather than NaN",
              "config-example", false},
    CheckInfo{"evaluate-output-bounds", S,
              "evaluate writes only out[0, out_size), leaves state->values and (on success) the "
              "error record untouched",
              "index outputs with the channel offsets; never write through the const state",
              "evaluate-phase-sweep", false},
    CheckInfo{
        "evaluate-invalid-arguments", S,
        "wrong sizes, NULL pointers, a short state struct, non-finite state values and phases "
        "outside [0, 1] give SEGUE_ERR_INVALID_ARGUMENT, and the instance stays usable",
        "check sizes and phase first (segue/plugin.hpp's trampoline does)", "evaluate-phase-sweep",
        false},
    CheckInfo{"evaluate-input-fuzz", S,
              "extreme and random states never crash evaluate; SEGUE_OK always comes with finite "
              "outputs, an error always with a message",
              "handle zero-length quaternions, huge and subnormal values", "evaluate-phase-sweep",
              false},
    CheckInfo{
        "determinism", S,
        "two instances fed the same calls, interleaved, give bit-identical outputs (no shared "
        "state)",
        "keep all mutable state in the instance, none in globals or statics",
        "evaluate-phase-sweep", false},
    CheckInfo{"reset-reproducibility", S, "after reset() the same calls reproduce the outputs",
              "reset every filter, timer and internal phase in reset()", "evaluate-phase-sweep",
              false},
    CheckInfo{"concurrent-instances", S,
              "4 instances evaluated on 4 threads at once agree with serial runs",
              "no unsynchronised global state; instances may run in parallel",
              "evaluate-phase-sweep", false},
    CheckInfo{"lifecycle-stress", S,
              "300 create/evaluate/destroy cycles (with failed creates between) run clean and leak "
              "no allocations",
              "free everything in destroy(); free partial work when create() fails",
              "evaluate-phase-sweep", true},
    CheckInfo{"realtime-allocation", S, "evaluate performs no heap allocation (interposed malloc)",
              "size buffers in the constructor; no std::vector growth, strings or new in evaluate",
              "evaluate-phase-sweep", true},
    CheckInfo{"evaluate-time", S, "evaluate's 99th-percentile time is within the budget",
              "precompute in create(); keep evaluate O(state size)", "evaluate-phase-sweep", false},
};

} // namespace

const char *status_name(Status status) noexcept {
   switch (status) {
   case Status::passed:
      return "PASSED";
   case Status::failed:
      return "FAILED";
   case Status::warning:
      return "WARNING";
   case Status::skipped:
      return "SKIPPED";
   case Status::crashed:
      return "CRASHED";
   case Status::timeout:
      return "TIMEOUT";
   }
   return "UNKNOWN";
}

bool parse_status(std::string_view name, Status &status) noexcept {
   for (Status s : {Status::passed, Status::failed, Status::warning, Status::skipped,
                    Status::crashed, Status::timeout})
      if (name == status_name(s)) {
         status = s;
         return true;
      }
   return false;
}

std::span<const CheckInfo> all_checks() noexcept {
   return checks;
}

const CheckInfo *find_check(std::string_view id) noexcept {
   for (const auto &c : checks)
      if (id == c.id)
         return &c;
   return nullptr;
}

} // namespace segue::conformance
