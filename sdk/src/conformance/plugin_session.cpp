#include "plugin_session.hpp"

#include <segue/host/plugin_scan.hpp>
#include <segue/host/skill_info.hpp>

#include <nlohmann/json.hpp>

#include <dlfcn.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace segue::conformance::detail {

void fail(std::string reason, std::string hint) {
   throw Verdict{Status::failed, std::move(reason), std::move(hint)};
}

std::string format(const char *fmt, ...) {
   char    buffer[1024];
   va_list args;
   va_start(args, fmt);
   std::vsnprintf(buffer, sizeof buffer, fmt, args);
   va_end(args);
   return buffer;
}

std::string quote(const std::string &text, std::size_t max) {
   std::string out = "\"";
   for (std::size_t i = 0; i < text.size() && i < max; ++i) {
      const auto c = static_cast<unsigned char>(text[i]);
      if (c == '"' || c == '\\')
         out += std::string("\\") + static_cast<char>(c);
      else if (c < 0x20 || c >= 0x7f)
         out += format("\\x%02x", c);
      else
         out += static_cast<char>(c);
   }
   if (text.size() > max)
      out += "...";
   return out + "\"";
}

std::string version_string(const segue_version_t &v) {
   return format("%u.%u.%u", v.major, v.minor, v.revision);
}

std::string status_code_name(segue_status_t code) {
   switch (code) {
   case SEGUE_OK:
      return "SEGUE_OK";
   case SEGUE_ERR_INVALID_ARGUMENT:
      return "SEGUE_ERR_INVALID_ARGUMENT";
   case SEGUE_ERR_INVALID_CONFIG:
      return "SEGUE_ERR_INVALID_CONFIG";
   case SEGUE_ERR_BAD_STATE:
      return "SEGUE_ERR_BAD_STATE";
   case SEGUE_ERR_UNSUPPORTED:
      return "SEGUE_ERR_UNSUPPORTED";
   case SEGUE_ERR_INTERNAL:
      return "SEGUE_ERR_INTERNAL";
   case SEGUE_ERR_NUMERICAL:
      return "SEGUE_ERR_NUMERICAL";
   default:
      return format("status %d", code);
   }
}

// ---- Library -------------------------------------------------------------------------------

Library::Library(const std::string &path) : path_(path) {
   handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
   if (handle_ == nullptr) {
      const char *why = dlerror();
      const auto  f = host::explain_loader_failure(why ? why : "unknown error");
      fail("dlopen(RTLD_NOW | RTLD_LOCAL) failed: " + f.reason, f.hint);
   }
   dlerror();
   entry_ = static_cast<const segue_entry_t *>(dlsym(handle_, SEGUE_ENTRY_SYMBOL));
   if (entry_ == nullptr) {
      dlclose(handle_);
      handle_ = nullptr;
      fail("the library has no symbol segue_entry",
           "define it with SEGUE_EXPORT_SKILLS(...) or `SEGUE_EXPORT const segue_entry_t "
           "segue_entry`");
   }
}

Library::~Library() {
   if (handle_ != nullptr)
      dlclose(handle_);
}

// ---- host ----------------------------------------------------------------------------------

namespace {
const void *SEGUE_ABI host_get_extension(const segue_host_t *host, const char *) {
   // host_data points at the TestHost (set below), so the count survives a moved-from host.
   auto *self = reinterpret_cast<TestHost *>(const_cast<void *>(
       static_cast<const void *>(reinterpret_cast<const char *>(host) - offsetof(TestHost, host))));
   ++self->calls;
   return nullptr;
}
} // namespace

TestHost::TestHost() {
   host.abi_version = SEGUE_ABI_VERSION_INIT;
   host.host_data = reinterpret_cast<void *>(sentinel);
   host.name = "segue check-plugin";
   host.version = "conformance";
   host.get_extension = &host_get_extension;
}

// ---- Session -------------------------------------------------------------------------------

Session::Session(const std::string &path) : library_(path) {
   const segue_entry_t &e = library_.entry();
   if (!segue_version_is_compatible(e.abi_version))
      fail("incompatible ABI " + version_string(e.abi_version));
   if (e.init == nullptr || e.deinit == nullptr || e.get_factory == nullptr)
      fail("segue_entry has a NULL function pointer");
   inited_ = guarded("segue_entry.init", [&] { return e.init(path.c_str()); });
   if (!inited_)
      fail("segue_entry.init() returned false");
   factory_ = static_cast<const segue_skill_factory_t *>(
       guarded("segue_entry.get_factory", [&] { return e.get_factory(SEGUE_SKILL_FACTORY_ID); }));
   if (factory_ == nullptr)
      fail("get_factory(\"" SEGUE_SKILL_FACTORY_ID "\") returned NULL");
   if (factory_->get_skill_count == nullptr || factory_->get_skill_descriptor == nullptr ||
       factory_->create == nullptr)
      fail("the skill factory has a NULL function pointer");
}

Session::~Session() {
   if (inited_)
      library_.entry().deinit();
}

uint32_t Session::count() const {
   return guarded("get_skill_count", [&] { return factory_->get_skill_count(factory_); });
}

const segue_descriptor_t *Session::descriptor(uint32_t index) const {
   return guarded("get_skill_descriptor",
                  [&] { return factory_->get_skill_descriptor(factory_, index); });
}

const segue_descriptor_t *Session::find(const std::string &id) const {
   const uint32_t n = count();
   for (uint32_t i = 0; i < n && i < host::max_skills; ++i) {
      const segue_descriptor_t *d = descriptor(i);
      if (d != nullptr && d->struct_size >= SEGUE_DESCRIPTOR_SIZE_MIN && d->id != nullptr &&
          id == d->id)
         return d;
   }
   fail("the library has no skill " + quote(id));
}

const segue_skill_t *Session::create(const char         *id,
                                     const char         *config,
                                     segue_error_t      *err,
                                     const segue_host_t *host) const {
   if (err != nullptr)
      *err = segue_error_t{};
   const segue_host_t *h = host != nullptr ? host : &host_.host;
   return guarded("create", [&] { return factory_->create(factory_, h, id, config, err); });
}

// ---- Instance ------------------------------------------------------------------------------

Instance &Instance::operator=(Instance &&o) noexcept {
   if (this != &o) {
      reset_ptr();
      p_ = o.p_;
      o.p_ = nullptr;
   }
   return *this;
}

void Instance::reset_ptr() {
   if (p_ != nullptr && p_->destroy != nullptr)
      p_->destroy(p_); // an exception here terminates the child: reported as CRASHED
   p_ = nullptr;
}

namespace {
std::string &config_override() {
   static std::string config;
   return config;
}
} // namespace

void set_config_override(std::string config) {
   config_override() = std::move(config);
}

std::vector<std::string> example_configs(const segue_descriptor_t &d) {
   if (!config_override().empty())
      return {config_override()};
   std::vector<std::string> out;
   if (d.config_schema_json != nullptr && d.config_schema_json[0] != '\0') {
      const auto schema = nlohmann::json::parse(d.config_schema_json, nullptr, false);
      if (schema.is_object() && schema.contains("examples") && schema["examples"].is_array())
         for (const auto &e : schema["examples"])
            if (e.is_object())
               out.push_back(e.dump());
   }
   if (out.empty())
      out.push_back("{}");
   return out;
}

Instance create_example(const Session &session, const segue_descriptor_t &d) {
   const std::string config = example_configs(d).front();
   segue_error_t     err{};
   Instance          inst(session.create(d.id, config.c_str(), &err));
   if (!inst)
      throw Verdict{Status::skipped,
                    "cannot create " + std::string(d.id) + " with its example config " +
                        quote(config) + " (see config-example)",
                    ""};
   if (inst->descriptor == nullptr || inst->evaluate == nullptr || inst->reset == nullptr ||
       inst->get_extension == nullptr || inst->destroy == nullptr)
      fail("the instance has a NULL member (descriptor or function pointer)");
   return inst;
}

// ---- state and output ----------------------------------------------------------------------

Layout layout_of(const segue_skill_t &instance) {
   const segue_descriptor_t *d = instance.descriptor;
   if (d == nullptr || d->struct_size < SEGUE_DESCRIPTOR_SIZE_MIN || d->channels == nullptr ||
       d->channel_count == 0 || d->channel_count > host::max_channels)
      fail("the instance descriptor is not usable (see descriptor-consistency)");
   Layout l;
   for (uint32_t i = 0; i < d->channel_count; ++i) {
      const segue_channel_t *c = d->channels[i];
      if (c == nullptr)
         fail(format("instance channel %u is NULL", i));
      const uint32_t n = segue_channel_output_size(c->geometry, c->dim, c->level);
      if (n == 0 || c->dim > host::max_channel_dim)
         fail(format("instance channel %u has no valid geometry/dim/level (%d/%u/%d)", i,
                     c->geometry, c->dim, c->level));
      l.channels.push_back(*c);
      l.state_size += c->dim;
      l.out_size += n;
   }
   return l;
}

void default_state(const Layout &layout, std::vector<double> &values) {
   values.assign(layout.state_size, 0.0);
   std::size_t k = 0;
   for (const auto &c : layout.channels) {
      if (c.geometry != SEGUE_GEOMETRY_EUCLIDEAN)
         values[k] = 1.0; // identity quaternion (w first) / first unit axis
      k += c.dim;
   }
}

void random_state(const Layout &layout, std::mt19937_64 &rng, std::vector<double> &values) {
   std::normal_distribution<double> normal(0.0, 1.0);
   values.assign(layout.state_size, 0.0);
   std::size_t k = 0;
   for (const auto &c : layout.channels) {
      double norm = 0.0;
      for (uint32_t i = 0; i < c.dim; ++i) {
         values[k + i] = normal(rng);
         norm += values[k + i] * values[k + i];
      }
      if (c.geometry != SEGUE_GEOMETRY_EUCLIDEAN) {
         norm = std::sqrt(norm);
         for (uint32_t i = 0; i < c.dim; ++i)
            values[k + i] = norm > 1e-9 ? values[k + i] / norm : (i == 0 ? 1.0 : 0.0);
      }
      k += c.dim;
   }
}

segue_status_t evaluate(const segue_skill_t &instance,
                        const double        *values,
                        uint32_t             values_size,
                        double               phase,
                        double               time,
                        double              *out,
                        uint32_t             out_size,
                        segue_error_t       *err) {
   const segue_state_t state{sizeof(segue_state_t), values_size, values, time, 0.01};
   return guarded("evaluate",
                  [&] { return instance.evaluate(&instance, &state, phase, out, out_size, err); });
}

Sequence make_sequence(const Layout &layout, std::size_t length, std::uint64_t seed) {
   std::mt19937_64     rng(seed);
   Sequence            s;
   std::vector<double> x, step;
   random_state(layout, rng, x);
   for (std::size_t k = 0; k < length; ++k) {
      random_state(layout, rng, step);
      std::size_t j = 0;
      for (const auto &c : layout.channels) {
         double norm = 0.0;
         for (uint32_t i = 0; i < c.dim; ++i) {
            x[j + i] += 0.05 * step[j + i];
            norm += x[j + i] * x[j + i];
         }
         if (c.geometry != SEGUE_GEOMETRY_EUCLIDEAN)
            for (uint32_t i = 0; i < c.dim; ++i)
               x[j + i] /= std::sqrt(norm);
         j += c.dim;
      }
      s.states.push_back(x);
      s.phases.push_back(length > 1 ? static_cast<double>(k) / static_cast<double>(length - 1)
                                    : 0.5);
   }
   return s;
}

std::vector<double> run_sequence(const segue_skill_t &instance,
                                 const Layout        &layout,
                                 const Sequence      &sequence,
                                 const char          *who) {
   std::vector<double> all(sequence.phases.size() * layout.out_size);
   for (std::size_t k = 0; k < sequence.phases.size(); ++k) {
      segue_error_t  err{};
      segue_status_t s = evaluate(instance, sequence.states[k].data(), layout.state_size,
                                  sequence.phases[k], 0.01 * static_cast<double>(k),
                                  all.data() + k * layout.out_size, layout.out_size, &err);
      if (s != SEGUE_OK)
         fail(format("%s: evaluate call %zu (phase %.3f) returned %s: %s", who, k,
                     sequence.phases[k], status_code_name(s).c_str(),
                     quote(err.message, 120).c_str()));
   }
   return all;
}

std::string first_difference(const std::vector<double> &expected,
                             const std::vector<double> &actual,
                             const Layout              &layout,
                             const Sequence            &sequence) {
   for (std::size_t i = 0; i < expected.size() && i < actual.size(); ++i)
      if (std::memcmp(&expected[i], &actual[i], sizeof(double)) != 0) {
         const std::size_t k = i / layout.out_size;
         return format("call %zu (phase %.3f), output %zu: %.17g vs %.17g", k, sequence.phases[k],
                       i % layout.out_size, expected[i], actual[i]);
      }
   return "";
}

} // namespace segue::conformance::detail

namespace segue::conformance {

const AllocCounter *alloc_counter() {
   static const AllocCounter counter = [] {
      AllocCounter c{};
      c.enable = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "segue_alloc_counter_enable"));
      c.allocations = reinterpret_cast<unsigned long (*)()>(
          dlsym(RTLD_DEFAULT, "segue_alloc_counter_allocations"));
      c.frees =
          reinterpret_cast<unsigned long (*)()>(dlsym(RTLD_DEFAULT, "segue_alloc_counter_frees"));
      return c;
   }();
   if (counter.enable == nullptr || counter.allocations == nullptr || counter.frees == nullptr)
      return nullptr;
   return &counter;
}

} // namespace segue::conformance
