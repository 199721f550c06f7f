#include "check_bodies.hpp"

#include <segue/host/skill_info.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <thread>

namespace segue::conformance::detail {
namespace {

Verdict pass(std::string reason) {
   return Verdict{Status::passed, std::move(reason), ""};
}

// Everything a skill check starts from.
struct Subject {
   explicit Subject(const Context &c) : session(c.library), factory(session.find(c.skill)) {}
   Session                   session;
   const segue_descriptor_t *factory;
   const char               *id() const { return factory->id; }
};

std::string first_non_finite(const double *out, uint32_t n) {
   for (uint32_t i = 0; i < n; ++i)
      if (!std::isfinite(out[i]))
         return format("output %u is %g", i, out[i]);
   return "";
}

// A unit-quaternion or unit-vector target channel must output a unit-norm value.
std::string first_non_unit(const Layout &l, const double *out) {
   uint32_t k = 0;
   for (std::size_t ci = 0; ci < l.channels.size(); ++ci) {
      const auto    &c = l.channels[ci];
      const uint32_t n = segue_channel_output_size(c.geometry, c.dim, c.level);
      if (c.level == SEGUE_LEVEL_TARGET && c.geometry != SEGUE_GEOMETRY_EUCLIDEAN) {
         double norm = 0.0;
         for (uint32_t i = 0; i < n; ++i)
            norm += out[k + i] * out[k + i];
         if (std::fabs(std::sqrt(norm) - 1.0) > 1e-6)
            return format("channel %zu (%s) is a unit target but has norm %.9g", ci, c.name,
                          std::sqrt(norm));
      }
      k += n;
   }
   return "";
}

// ---- config --------------------------------------------------------------------------------

Verdict config_example(Context &c) {
   Subject    s(c);
   const auto configs = example_configs(*s.factory);
   for (const auto &config : configs) {
      segue_error_t err{};
      Instance      inst(s.session.create(s.id(), config.c_str(), &err));
      if (!inst)
         fail("create(" + quote(s.id()) + ", " + quote(config, 200) + ") failed with " +
              status_code_name(err.code) + ": " + quote(err.message, 200));
      std::vector<std::string> nulls;
      if (inst->descriptor == nullptr)
         nulls.push_back("descriptor");
      if (inst->reset == nullptr)
         nulls.push_back("reset");
      if (inst->evaluate == nullptr)
         nulls.push_back("evaluate");
      if (inst->get_extension == nullptr)
         nulls.push_back("get_extension");
      if (inst->destroy == nullptr)
         nulls.push_back("destroy");
      if (!nulls.empty()) {
         std::string list;
         for (const auto &n : nulls)
            list += (list.empty() ? "" : ", ") + n;
         fail("the instance has NULL members: " + list,
              "fill every member of segue_skill_t (or use SEGUE_EXPORT_SKILLS)");
      }
   }
   const bool declared = configs.size() > 1 || configs.front() != "{}";
   return pass(declared ? format("created with each of the %zu example config(s)", configs.size())
                        : std::string("created with \"{}\" (the schema declares no examples)"));
}

Verdict host_usage(Context &c) {
   Subject        s(c);
   TestHost      &h = s.session.host();
   const auto     snapshot = h.host;
   const Instance inst = create_example(s.session, *s.factory);
   if (h.calls != 0)
      fail(format("create() called host.get_extension %d time(s)", h.calls));
   if (std::memcmp(&snapshot, &h.host, sizeof snapshot) != 0)
      fail("create() modified the host struct (host_data is reserved for the host)");
   return pass("create() neither calls nor modifies the host");
}

Verdict descriptor_consistency(Context &c) {
   Subject                   s(c);
   const Instance            inst = create_example(s.session, *s.factory);
   const segue_descriptor_t *d = inst->descriptor;
   auto                      problems = host::descriptor_problems(d, true);
   // Compared only with a valid factory descriptor (descriptor-fields reports an invalid one).
   if (problems.empty() && host::descriptor_problems(s.factory, false).empty())
      problems =
          host::instance_problems(host::to_skill_info(d, ""), host::to_skill_info(s.factory, ""));
   if (!problems.empty())
      fail("instance descriptor: " + problems.front() +
           (problems.size() > 1 ? format(" (+%zu more)", problems.size() - 1) : ""));
   const Layout l = layout_of(*inst);
   return pass(format("instance descriptor matches; state %u values, output %u values",
                      l.state_size, l.out_size));
}

// A JSON value whose type the schema `types` does not allow.
nlohmann::json wrong_typed(const nlohmann::json &types) {
   auto allowed = [&](const char *t) {
      if (types.is_string())
         return types == t || (std::strcmp(t, "integer") == 0 && types == "number");
      if (types.is_array())
         for (const auto &x : types)
            if (x == t || (std::strcmp(t, "integer") == 0 && x == "number"))
               return true;
      return false;
   };
   if (!allowed("string"))
      return "segue-conformance: wrong type";
   if (!allowed("object"))
      return nlohmann::json{{"segue-conformance", 1}};
   if (!allowed("number"))
      return 1234.5;
   return nullptr;
}

Verdict config_invalid(Context &c) {
   Subject s(c);
   struct Case {
      std::string config, what, key;
   };
   std::vector<Case> cases = {
       {"", "an empty string", ""}, {"not json", "text that is not JSON", ""},
       {"{", "truncated JSON", ""}, {"{\"a\":}", "malformed JSON", ""},
       {"[]", "an array", ""},      {"42", "a number", ""},
       {"null", "null", ""},        {"\"{}\"", "a string", ""}};
   nlohmann::json base = nlohmann::json::parse(example_configs(*s.factory).front());
   if (s.factory->config_schema_json != nullptr && s.factory->config_schema_json[0] != '\0') {
      const auto schema = nlohmann::json::parse(s.factory->config_schema_json, nullptr, false);
      if (schema.is_object() && schema.contains("properties") && schema["properties"].is_object())
         for (const auto &[key, prop] : schema["properties"].items()) {
            if (!prop.is_object() || !prop.contains("type"))
               continue;
            nlohmann::json bad = wrong_typed(prop["type"]);
            if (bad.is_null())
               continue;
            nlohmann::json config = base;
            config[key] = bad;
            cases.push_back({config.dump(), "key '" + key + "' with a wrong type", key});
         }
      if (schema.is_object() && schema.contains("additionalProperties") &&
          schema["additionalProperties"] == false) {
         nlohmann::json config = base;
         config["segue_conformance_key"] = 1;
         cases.push_back(
             {config.dump(), "an unknown key the schema forbids", "segue_conformance_key"});
      }
   }
   for (const auto &k : cases) {
      segue_error_t err{};
      Instance      inst(s.session.create(s.id(), k.config.c_str(), &err));
      if (inst)
         fail("create() accepted " + k.what + ": " + quote(k.config, 120),
              "parse and validate the whole config in create(); reject what the schema forbids");
      if (err.code != SEGUE_ERR_INVALID_CONFIG)
         fail("create() rejected " + k.what + " with " + status_code_name(err.code) +
              " in the error record; expected SEGUE_ERR_INVALID_CONFIG");
      if (err.message[0] == '\0')
         fail("create() rejected " + k.what + " without an error message");
      if (!k.key.empty() && std::strstr(err.message, k.key.c_str()) == nullptr)
         fail("the message for " + k.what + " does not name the key: " + quote(err.message, 120),
              "name the offending key in the message (segue::ConfigError does)");
   }
   return pass(format("%zu invalid configs rejected with SEGUE_ERR_INVALID_CONFIG and a message",
                      cases.size()));
}

nlohmann::json random_json(std::mt19937_64 &rng, int depth) {
   switch (rng() % (depth > 2 ? 5 : 7)) {
   case 0:
      return nullptr;
   case 1:
      return (rng() & 1) != 0;
   case 2: {
      static const double extremes[] = {0.0, -1.0, 1e308, -1e308, 1e-310, 3.5, -7.0, 1e9, 2.0};
      return extremes[rng() % std::size(extremes)];
   }
   case 3:
      return static_cast<std::int64_t>(rng() % 2000) - 1000;
   case 4:
      return std::string(rng() % 8, static_cast<char>('a' + rng() % 26));
   case 5: {
      nlohmann::json a = nlohmann::json::array();
      for (unsigned i = rng() % 6; i > 0; --i)
         a.push_back(random_json(rng, depth + 1));
      return a;
   }
   default: {
      nlohmann::json o = nlohmann::json::object();
      for (unsigned i = rng() % 4; i > 0; --i)
         o[std::string(1, static_cast<char>('a' + rng() % 26))] = random_json(rng, depth + 1);
      return o;
   }
   }
}

Verdict config_fuzz(Context &c) {
   Subject         s(c);
   std::mt19937_64 rng(c.seed);
   const auto      base = nlohmann::json::parse(example_configs(*s.factory).front());
   int             accepted = 0, rejected = 0;
   for (int i = 0; i < 200; ++i) {
      std::string config;
      if (i % 3 == 0) { // random bytes
         for (unsigned k = rng() % 48; k > 0; --k)
            config += static_cast<char>(1 + rng() % 255);
      } else if (i % 3 == 1 && base.is_object() && !base.empty()) { // one key mutated or removed
         nlohmann::json m = base;
         auto           it = m.begin();
         std::advance(it, static_cast<long>(rng() % m.size()));
         if (rng() % 4 == 0)
            m.erase(it);
         else
            *it = random_json(rng, 1);
         config = m.dump();
      } else {
         nlohmann::json o = nlohmann::json::object();
         for (const auto &[k, v] : base.items())
            o[k] = rng() % 2 ? v : random_json(rng, 1);
         o[std::string(1, static_cast<char>('a' + rng() % 26))] = random_json(rng, 1);
         config = o.dump();
      }
      segue_error_t err{};
      Instance      inst(s.session.create(s.id(), config.c_str(), &err));
      if (!inst) {
         ++rejected;
         if (err.code == SEGUE_OK || err.message[0] == '\0')
            fail("create(" + quote(config, 80) +
                 ") returned NULL without an error code and message" +
                 format(" (seed %llu)", static_cast<unsigned long long>(c.seed)));
         continue;
      }
      ++accepted;
      const Layout        l = layout_of(*inst);
      std::vector<double> x, out(l.out_size);
      default_state(l, x);
      segue_error_t  e{};
      segue_status_t st =
          evaluate(*inst, x.data(), l.state_size, 0.5, 0.0, out.data(), l.out_size, &e);
      if (st == SEGUE_OK && !first_non_finite(out.data(), l.out_size).empty())
         fail("accepted config " + quote(config, 80) + " then returned SEGUE_OK with " +
              first_non_finite(out.data(), l.out_size));
   }
   return pass(format("200 fuzzed configs: %d rejected cleanly, %d accepted and usable (seed %llu)",
                      rejected, accepted, static_cast<unsigned long long>(c.seed)));
}

Verdict query_nonexistent_extension(Context &c) {
   Subject        s(c);
   const Instance inst = create_example(s.session, *s.factory);
   for (const char *id :
        {"", "segue.no-such-extension/1", "segue.lyapunov/999", "x", "SEGUE.RECONFIGURE/1"})
      if (guarded("get_extension", [&] { return inst->get_extension(inst.get(), id); }))
         fail("get_extension(" + quote(id) + ") returned non-NULL for an unknown id");
   return pass("unknown extension ids give NULL");
}

// ---- evaluate ------------------------------------------------------------------------------

Verdict evaluate_phase_sweep(Context &c) {
   Subject             s(c);
   const Instance      inst = create_example(s.session, *s.factory);
   const Layout        l = layout_of(*inst);
   std::mt19937_64     rng(c.seed);
   std::vector<double> x, out(l.out_size);
   int                 calls = 0;
   for (int k = 0; k <= 20; ++k) {
      if (k == 0)
         default_state(l, x);
      else
         random_state(l, rng, x);
      for (int i = 0; i <= 100; ++i) {
         const double   phase = i / 100.0;
         segue_error_t  err{};
         segue_status_t st = evaluate(*inst, x.data(), l.state_size, phase, 0.01 * calls,
                                      out.data(), l.out_size, &err);
         ++calls;
         const std::string where =
             format("phase %.2f, %s state", phase, k ? "a random" : "the default");
         if (st != SEGUE_OK)
            fail("evaluate(" + where + ") returned " + status_code_name(st) + ": " +
                 quote(err.message, 120));
         if (auto bad = first_non_finite(out.data(), l.out_size); !bad.empty())
            fail("evaluate(" + where + ") returned SEGUE_OK but " + bad);
         if (auto bad = first_non_unit(l, out.data()); !bad.empty())
            fail("evaluate(" + where + "): " + bad);
      }
   }
   return pass(format("%d calls (21 states x 101 phases): SEGUE_OK, finite outputs", calls));
}

constexpr std::size_t kGuard = 16;
std::uint64_t         canary_bits(std::size_t i) {
           return 0x7FF8DEADBEEF0000ull + i;
}

Verdict evaluate_output_bounds(Context &c) {
   Subject             s(c);
   const Instance      inst = create_example(s.session, *s.factory);
   const Layout        l = layout_of(*inst);
   std::mt19937_64     rng(c.seed);
   std::vector<double> out(l.out_size + 2 * kGuard), state(l.state_size + 2 * kGuard), x;
   auto                fill = [](std::vector<double> &v) {
      for (std::size_t i = 0; i < v.size(); ++i) {
         const std::uint64_t b = canary_bits(i);
         std::memcpy(&v[i], &b, sizeof b);
      }
   };
   int calls = 0;
   for (int k = 0; k < 5; ++k) {
      if (k == 0)
         default_state(l, x);
      else
         random_state(l, rng, x);
      for (int i = 0; i <= 100; i += 5) {
         fill(out);
         fill(state);
         std::copy(x.begin(), x.end(), state.begin() + kGuard);
         const std::vector<double> state_before = state;
         segue_error_t             err;
         std::memset(&err, 0xA5, sizeof err);
         segue_error_t  err_before = err;
         segue_status_t st = evaluate(*inst, state.data() + kGuard, l.state_size, i / 100.0,
                                      0.01 * calls++, out.data() + kGuard, l.out_size, &err);
         if (st != SEGUE_OK)
            fail("evaluate returned " + status_code_name(st) + " (see evaluate-phase-sweep)");
         for (std::size_t j = 0; j < out.size(); ++j) {
            if (j >= kGuard && j < kGuard + l.out_size)
               continue;
            std::uint64_t b;
            std::memcpy(&b, &out[j], sizeof b);
            if (b != canary_bits(j))
               fail(format("evaluate wrote out[%ld], outside out[0, %u)",
                           static_cast<long>(j) - static_cast<long>(kGuard), l.out_size));
         }
         if (std::memcmp(state.data(), state_before.data(), state.size() * sizeof(double)) != 0) {
            std::size_t j = 0;
            while (std::memcmp(&state[j], &state_before[j], sizeof(double)) == 0)
               ++j;
            fail(format(
                     "evaluate modified the input: state->values[%ld] changed from %.17g to %.17g",
                     static_cast<long>(j) - static_cast<long>(kGuard), state_before[j], state[j]),
                 "state->values is const and owned by the host: copy it before changing it");
         }
         if (std::memcmp(&err, &err_before, sizeof err) != 0)
            fail("evaluate returned SEGUE_OK but wrote into the error record",
                 "touch the error record only on failure");
      }
   }
   return pass(format("%d calls: no write outside out[0, %u), inputs and error record untouched",
                      calls, l.out_size));
}

Verdict evaluate_invalid_arguments(Context &c) {
   Subject             s(c);
   const Instance      inst = create_example(s.session, *s.factory);
   const Layout        l = layout_of(*inst);
   std::vector<double> x, out(l.out_size + 2);
   default_state(l, x);
   x.resize(l.state_size + 2, 0.0);
   const double nan = std::numeric_limits<double>::quiet_NaN();
   const double inf = std::numeric_limits<double>::infinity();
   struct Case {
      const char *what;
      bool        null_state = false, null_out = false, null_values = false, null_err = false;
      uint32_t    struct_size, values_size, out_size;
      double      phase = 0.5;
      int         poison = -1; // index of a state value set to NaN (or inf if < -1)
      double      poison_value = 0.0;
   };
   const uint32_t    S = sizeof(segue_state_t), n = l.state_size, m = l.out_size;
   std::vector<Case> cases = {
       {"out_size one too small", false, false, false, false, S, n, m - 1},
       {"out_size one too large", false, false, false, false, S, n, m + 1},
       {"out_size 0", false, false, false, false, S, n, 0},
       {"values_size one too large", false, false, false, false, S, n + 1, m},
       {"a NULL state", true, false, false, false, S, n, m},
       {"a NULL out", false, true, false, false, S, n, m},
       {"state struct_size 4", false, false, false, false, 4, n, m},
       {"phase -0.1", false, false, false, false, S, n, m, -0.1},
       {"phase 1.1", false, false, false, false, S, n, m, 1.1},
       {"phase NaN", false, false, false, false, S, n, m, nan},
       {"phase +inf", false, false, false, false, S, n, m, inf},
       {"out_size wrong and err NULL", false, false, false, true, S, n, m + 1},
   };
   if (n > 0) {
      cases.push_back({"values_size one too small", false, false, false, false, S, n - 1, m});
      cases.push_back({"NULL values with values_size > 0", false, false, true, false, S, n, m});
      cases.push_back({"a NaN state value", false, false, false, false, S, n, m, 0.5, 0, nan});
      cases.push_back(
          {"an infinite state value", false, false, false, false, S, n, m, 0.5, 0, inf});
   }
   for (const auto &k : cases) {
      std::vector<double> values = x;
      if (k.poison >= 0)
         values[static_cast<std::size_t>(k.poison)] = k.poison_value;
      const segue_state_t state{k.struct_size, k.values_size,
                                k.null_values ? nullptr : values.data(), 0.0, 0.01};
      segue_error_t       err{};
      segue_status_t      st = guarded("evaluate", [&] {
         return inst->evaluate(inst.get(), k.null_state ? nullptr : &state, k.phase,
                               k.null_out ? nullptr : out.data(), k.out_size,
                               k.null_err ? nullptr : &err);
      });
      if (st != SEGUE_ERR_INVALID_ARGUMENT)
         fail(std::string("evaluate with ") + k.what + " returned " + status_code_name(st) +
              "; expected SEGUE_ERR_INVALID_ARGUMENT");
      if (!k.null_err && (err.code != st || err.message[0] == '\0'))
         fail(std::string("evaluate with ") + k.what +
              " did not fill the error record (code and message)");
   }
   segue_error_t  err{};
   segue_status_t st = evaluate(*inst, x.data(), n, 0.5, 0.0, out.data(), m, &err);
   if (st != SEGUE_OK)
      fail("after rejected calls a valid evaluate returned " + status_code_name(st) + ": " +
               quote(err.message, 120),
           "a rejected call must not break the instance");
   return pass(format("%zu invalid calls rejected with SEGUE_ERR_INVALID_ARGUMENT; instance still "
                      "usable",
                      cases.size()));
}

Verdict evaluate_input_fuzz(Context &c) {
   Subject                                s(c);
   const Instance                         inst = create_example(s.session, *s.factory);
   const Layout                           l = layout_of(*inst);
   std::mt19937_64                        rng(c.seed);
   std::vector<double>                    x(l.state_size), out(l.out_size);
   static const double                    extremes[] = {0.0,
                                                        -0.0,
                                                        1e300,
                                                        -1e300,
                                                        1e-310,
                                                        -1e-310,
                                                        1e10,
                                                        -1e10,
                                                        1e-300,
                                                        std::numeric_limits<double>::max(),
                                                        std::numeric_limits<double>::lowest(),
                                                        std::numeric_limits<double>::min()};
   std::uniform_real_distribution<double> uni(-1.0, 1.0);
   int                                    ok = 0, errors = 0;
   for (int i = 0; i < 500; ++i) {
      for (auto &v : x)
         v = rng() % 3 == 0 ? extremes[rng() % std::size(extremes)] : uni(rng) * 10.0;
      const double   phase = i % 10 == 0 ? 0.0 : (i % 10 == 1 ? 1.0 : (rng() % 1000) / 999.0);
      segue_error_t  err{};
      segue_status_t st =
          evaluate(*inst, x.data(), l.state_size, phase, 0.01 * i, out.data(), l.out_size, &err);
      if (st == SEGUE_OK) {
         ++ok;
         if (auto bad = first_non_finite(out.data(), l.out_size); !bad.empty())
            fail("evaluate returned SEGUE_OK with " + bad +
                     format(" for an extreme state (call %d, seed %llu)", i,
                            static_cast<unsigned long long>(c.seed)),
                 "return SEGUE_ERR_NUMERICAL (or clamp) instead of a non-finite output");
      } else {
         ++errors;
         if (err.code != st || err.message[0] == '\0')
            fail("evaluate returned " + status_code_name(st) +
                 " for an extreme state without filling the error record");
      }
   }
   return pass(
       format("500 extreme/random states: %d OK with finite outputs, %d clean errors", ok, errors));
}

Verdict determinism(Context &c) {
   Subject        s(c);
   const Instance reference = create_example(s.session, *s.factory);
   const Layout   l = layout_of(*reference);
   const Sequence seq = make_sequence(l, 200, c.seed);
   const auto     expected = run_sequence(*reference, l, seq, "instance 1");
   const Instance a = create_example(s.session, *s.factory),
                  b = create_example(s.session, *s.factory);
   std::vector<double> out_a(expected.size()), out_b(expected.size());
   for (std::size_t k = 0; k < seq.phases.size(); ++k) {
      for (int which = 0; which < 2; ++which) {
         const Instance &inst = which ? b : a;
         double         *out = (which ? out_b : out_a).data() + k * l.out_size;
         segue_error_t   err{};
         if (evaluate(*inst, seq.states[k].data(), l.state_size, seq.phases[k], 0.01 * k, out,
                      l.out_size, &err) != SEGUE_OK)
            fail(format("evaluate call %zu failed: ", k) + quote(err.message, 120));
      }
   }
   if (auto d = first_difference(expected, out_a, l, seq); !d.empty())
      fail("two instances fed the same calls (interleaved) differ from a fresh one: " + d);
   if (auto d = first_difference(expected, out_b, l, seq); !d.empty())
      fail("two instances fed the same calls (interleaved) differ from a fresh one: " + d);
   return pass("3 instances, 200 calls each (two interleaved): bit-identical outputs");
}

Verdict reset_reproducibility(Context &c) {
   Subject        s(c);
   const Instance inst = create_example(s.session, *s.factory);
   const Layout   l = layout_of(*inst);
   const Sequence seq = make_sequence(l, 200, c.seed);
   const auto     first = run_sequence(*inst, l, seq, "before reset");
   segue_error_t  err{};
   if (auto st = guarded("reset", [&] { return inst->reset(inst.get(), &err); }); st != SEGUE_OK)
      fail("reset() returned " + status_code_name(st) + ": " + quote(err.message, 120));
   const auto second = run_sequence(*inst, l, seq, "after reset");
   if (auto d = first_difference(first, second, l, seq); !d.empty())
      fail("after reset() the same calls give different outputs: " + d);
   return pass("reset() reproduces 200 outputs bit for bit");
}

Verdict concurrent_instances(Context &c) {
   Subject               s(c);
   constexpr int         threads = 4;
   std::vector<Instance> insts;
   for (int t = 0; t < threads; ++t)
      insts.push_back(create_example(s.session, *s.factory));
   const Layout                     l = layout_of(*insts[0]);
   std::vector<Sequence>            seqs;
   std::vector<std::vector<double>> serial, parallel(threads);
   for (int t = 0; t < threads; ++t) {
      seqs.push_back(make_sequence(l, 2000, c.seed + static_cast<unsigned>(t)));
      const Instance fresh = create_example(s.session, *s.factory);
      serial.push_back(run_sequence(*fresh, l, seqs[t], "serial run"));
   }
   std::atomic<int>                ready{0};
   std::vector<std::thread>        pool;
   std::vector<std::exception_ptr> errors(threads);
   for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
         try {
            ready.fetch_add(1);
            while (ready.load() < threads) {
            }
            parallel[t] = run_sequence(*insts[t], l, seqs[t], "concurrent run");
         } catch (...) {
            errors[t] = std::current_exception();
         }
      });
   for (auto &th : pool)
      th.join();
   for (auto &e : errors)
      if (e)
         std::rethrow_exception(e);
   for (int t = 0; t < threads; ++t)
      if (auto d = first_difference(serial[t], parallel[t], l, seqs[t]); !d.empty())
         fail(format("thread %d's instance differs from its serial run: ", t) + d);
   return pass("4 threads x 2000 calls agree bit for bit with serial runs");
}

Verdict lifecycle_stress(Context &c) {
   Subject             s(c);
   const std::string   config = example_configs(*s.factory).front();
   const AllocCounter *counter = alloc_counter();
   Layout              l;
   {
      const Instance probe = create_example(s.session, *s.factory);
      l = layout_of(*probe);
   }
   std::vector<double> x, out(l.out_size);
   default_state(l, x);
   constexpr int cycles = 300, warmup = 50;
   for (int i = 0; i < cycles; ++i) {
      if (i == warmup && counter)
         counter->enable(1);
      segue_error_t err{};
      if (i % 10 == 0) {
         Instance bad(s.session.create(s.id(), "{\"segue\":", &err));
         if (bad)
            fail("create() accepted a truncated config (see config-invalid)");
      }
      Instance inst(s.session.create(s.id(), config.c_str(), &err));
      if (!inst)
         fail(format("create() failed at cycle %d: ", i) + quote(err.message, 120));
      for (int k = 0; k < 3; ++k)
         if (evaluate(*inst, x.data(), l.state_size, k / 2.0, 0.01 * k, out.data(), l.out_size,
                      &err) != SEGUE_OK)
            fail(format("evaluate failed at cycle %d: ", i) + quote(err.message, 120));
   }
   if (counter == nullptr)
      return pass(format("%d create/evaluate/destroy cycles (leaks not counted: no allocation "
                         "counter)",
                         cycles));
   counter->enable(0);
   const long net = static_cast<long>(counter->allocations()) - static_cast<long>(counter->frees());
   if (net >= (cycles - warmup) / 2)
      fail(format("%ld allocations were never freed over %d create/destroy cycles (~%.1f per "
                  "cycle)",
                  net, cycles - warmup, static_cast<double>(net) / (cycles - warmup)));
   return pass(
       format("%d create/evaluate/destroy cycles; %ld net allocations after warm-up", cycles, net));
}

Verdict realtime_allocation(Context &c) {
   const AllocCounter *counter = alloc_counter();
   if (counter == nullptr)
      return Verdict{Status::skipped, "the allocation counter is not preloaded",
                     "build target segue_alloc_counter, or set SEGUE_ALLOC_COUNTER to its path "
                     "(not available in sanitizer builds)"};
   Subject                          s(c);
   const Instance                   inst = create_example(s.session, *s.factory);
   const Layout                     l = layout_of(*inst);
   std::mt19937_64                  rng(c.seed);
   std::vector<double>              x, out(l.out_size);
   std::vector<std::vector<double>> states;
   for (int k = 0; k < 4; ++k) {
      k == 0 ? default_state(l, x) : random_state(l, rng, x);
      states.push_back(x);
   }
   segue_error_t err{};
   int           calls = 0;
   const auto    before = counter->allocations();
   const auto    frees0 = counter->frees();
   counter->enable(1);
   for (const auto &st : states)
      for (int i = 0; i <= 100; ++i, ++calls)
         (void)evaluate(*inst, st.data(), l.state_size, i / 100.0, 0.01 * calls, out.data(),
                        l.out_size, &err);
   counter->enable(0);
   const auto allocs = counter->allocations() - before, frees = counter->frees() - frees0;
   if (allocs != 0 || frees != 0)
      fail(format("%lu heap allocation(s) and %lu free(s) in %d evaluate calls", allocs, frees,
                  calls));
   return pass(format("0 heap allocations in %d evaluate calls", calls));
}

Verdict evaluate_time(Context &c) {
   Subject             s(c);
   const Instance      inst = create_example(s.session, *s.factory);
   const Layout        l = layout_of(*inst);
   const Sequence      seq = make_sequence(l, 200, c.seed);
   std::vector<double> out(l.out_size), us;
   constexpr int       calls = 3000;
   us.reserve(calls);
   for (int i = 0; i < calls + 100; ++i) {
      const std::size_t k = static_cast<std::size_t>(i) % seq.phases.size();
      segue_error_t     err{};
      const auto        t0 = std::chrono::steady_clock::now();
      const auto st = evaluate(*inst, seq.states[k].data(), l.state_size, seq.phases[k], 0.01 * i,
                               out.data(), l.out_size, &err);
      const auto t1 = std::chrono::steady_clock::now();
      if (st != SEGUE_OK)
         fail("evaluate returned " + status_code_name(st) + ": " + quote(err.message, 120));
      if (i >= 100)
         us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
   }
   std::sort(us.begin(), us.end());
   const double p50 = us[us.size() / 2], p99 = us[us.size() * 99 / 100], max = us.back();
   const auto text = format("p50 %.2f us, p99 %.2f us, max %.1f us over %d calls (budget %.0f us)",
                            p50, p99, max, calls, c.budget_us);
   if (p99 > c.budget_us)
      return Verdict{Status::warning, text, ""};
   return pass(text);
}

} // namespace

bool run_skill_check(const std::string &id, Context &c, Verdict &v) {
   using Body = Verdict (*)(Context &);
   static const std::pair<const char *, Body> bodies[] = {
       {"config-example", config_example},
       {"host-usage", host_usage},
       {"descriptor-consistency", descriptor_consistency},
       {"config-invalid", config_invalid},
       {"config-fuzz", config_fuzz},
       {"query-nonexistent-extension", query_nonexistent_extension},
       {"evaluate-phase-sweep", evaluate_phase_sweep},
       {"evaluate-output-bounds", evaluate_output_bounds},
       {"evaluate-invalid-arguments", evaluate_invalid_arguments},
       {"evaluate-input-fuzz", evaluate_input_fuzz},
       {"determinism", determinism},
       {"reset-reproducibility", reset_reproducibility},
       {"concurrent-instances", concurrent_instances},
       {"lifecycle-stress", lifecycle_stress},
       {"realtime-allocation", realtime_allocation},
       {"evaluate-time", evaluate_time},
   };
   for (const auto &[name, body] : bodies)
      if (id == name) {
         v = body(c);
         return true;
      }
   return false;
}

} // namespace segue::conformance::detail
