#include "check_bodies.hpp"

#include <segue/conformance/elf_exports.hpp>
#include <segue/host/skill_info.hpp>

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <set>

namespace segue::conformance::detail {
namespace {

Verdict pass(std::string reason) {
   return Verdict{Status::passed, std::move(reason), ""};
}

std::string join(const std::vector<std::string> &items, std::size_t max, const char *sep = ", ") {
   std::string out;
   for (std::size_t i = 0; i < items.size() && i < max; ++i)
      out += (i ? sep : "") + items[i];
   if (items.size() > max)
      out += format(" (+%zu more)", items.size() - max);
   return out;
}

Verdict exports_only_entry(Context &c) {
   DynamicInfo info;
   try {
      info = read_dynamic_info(c.library);
   } catch (const std::exception &e) {
      fail(e.what(), "a plugin is an ELF64 shared library (add_library(... MODULE ...))");
   }
   std::vector<std::string> others;
   bool                     has_entry = false;
   for (const auto &s : info.exported)
      (s == SEGUE_ENTRY_SYMBOL ? has_entry = true : (others.push_back(s), false));
   if (!has_entry)
      fail("segue_entry is not exported (.dynsym)" +
           (others.empty() ? std::string() : "; exported instead: " + join(others, 5)));
   if (!others.empty())
      fail(format("%zu superfluous exported symbols: ", others.size()) + join(others, 5));
   return pass("only segue_entry is exported");
}

Verdict linked_libraries(Context &c) {
   DynamicInfo info;
   try {
      info = read_dynamic_info(c.library);
   } catch (const std::exception &e) {
      fail(e.what());
   }
   static const std::set<std::string> runtime = {
       "libc.so.6",       "libm.so.6",  "libstdc++.so.6", "libgcc_s.so.1",
       "libpthread.so.0", "libdl.so.2", "librt.so.1",     "ld-linux-x86-64.so.2"};
   std::vector<std::string> extra;
   for (const auto &n : info.needed)
      if (runtime.count(n) == 0)
         extra.push_back(n);
   if (!extra.empty())
      return Verdict{Status::warning, "needs libraries beyond the C/C++ runtime: " + join(extra, 5),
                     ""};
   return pass(info.needed.empty() ? std::string("needs no shared library")
                                   : "needs only " + join(info.needed, 8));
}

Verdict load_rtld_now(Context &c) {
   Library lib(c.library);
   return pass("loads with RTLD_NOW | RTLD_LOCAL; segue_entry resolves");
}

Verdict entry_version(Context &c) {
   Library               lib(c.library);
   const segue_version_t v = lib.entry().abi_version;
   const segue_version_t host = SEGUE_ABI_VERSION_INIT;
   c.extra["abi_version"] = version_string(v);
   if (!segue_version_is_compatible(v))
      fail("plugin ABI " + version_string(v) + ", host ABI " + version_string(host) +
           ": the major versions differ, so the layouts are incompatible");
   std::string note =
       v.minor > host.minor ? " (newer minor: fields beyond the host's are ignored)" : "";
   return pass("plugin ABI " + version_string(v) + ", host ABI " + version_string(host) + note);
}

Verdict entry_null_pointers(Context &c) {
   Library                  lib(c.library);
   const segue_entry_t     &e = lib.entry();
   std::vector<std::string> nulls;
   if (e.init == nullptr)
      nulls.push_back("segue_entry.init");
   if (e.deinit == nullptr)
      nulls.push_back("segue_entry.deinit");
   if (e.get_factory == nullptr)
      nulls.push_back("segue_entry.get_factory");
   if (!nulls.empty())
      fail("NULL function pointer: " + join(nulls, 3));
   if (!guarded("segue_entry.init", [&] { return e.init(c.library.c_str()); }))
      fail("segue_entry.init() returned false");
   const auto *f = static_cast<const segue_skill_factory_t *>(
       guarded("get_factory", [&] { return e.get_factory(SEGUE_SKILL_FACTORY_ID); }));
   if (f == nullptr) {
      e.deinit();
      fail("get_factory(\"" SEGUE_SKILL_FACTORY_ID "\") returned NULL",
           "return your segue_skill_factory_t for SEGUE_SKILL_FACTORY_ID");
   }
   if (f->get_skill_count == nullptr)
      nulls.push_back("factory.get_skill_count");
   if (f->get_skill_descriptor == nullptr)
      nulls.push_back("factory.get_skill_descriptor");
   if (f->create == nullptr)
      nulls.push_back("factory.create");
   e.deinit();
   if (!nulls.empty())
      fail("NULL function pointer: " + join(nulls, 3));
   return pass("entry and factory function tables are complete");
}

Verdict init_deinit_refcount(Context &c) {
   Library              lib(c.library);
   const segue_entry_t &e = lib.entry();
   auto init = [&] { return guarded("init", [&] { return e.init(c.library.c_str()); }); };
   auto factory = [&] {
      return guarded("get_factory", [&] { return e.get_factory(SEGUE_SKILL_FACTORY_ID); });
   };
   auto deinit = [&] { guarded("deinit", [&] { e.deinit(); }); };
   if (!init())
      fail("first init() returned false");
   if (!init()) {
      deinit();
      fail("a second, nested init() returned false (init must be reference-counted)");
   }
   deinit();
   if (factory() == nullptr) {
      deinit();
      fail("after init, init, deinit the library is still initialised once, but get_factory "
           "returned NULL");
   }
   deinit();
   if (!init())
      fail("init() after the last deinit() returned false (the library cannot be re-initialised)");
   const bool ok = factory() != nullptr;
   deinit();
   if (!ok)
      fail("get_factory returned NULL after re-initialisation");
   return pass("init x2 / deinit x2 nest; init works again after the last deinit");
}

Verdict query_nonexistent_factory(Context &c) {
   Session                  s(c.library);
   std::vector<std::string> ids = {"",
                                   "segue.skill-factory/2",
                                   "segue.skill-factory/1x",
                                   "segue.skill-factory/",
                                   "SEGUE.SKILL-FACTORY/1",
                                   "segue.skill-factory/1 ",
                                   "clap.plugin-factory"};
   std::mt19937_64          rng(c.seed);
   for (int i = 0; i < 10; ++i) {
      std::string id;
      const auto  n = rng() % 40 + 1;
      for (unsigned k = 0; k < n; ++k)
         id += static_cast<char>(' ' + rng() % 94);
      ids.push_back(id);
   }
   for (const auto &id : ids)
      if (guarded("get_factory", [&] { return s.library().entry().get_factory(id.c_str()); }))
         fail("get_factory(" + quote(id) + ") returned non-NULL for an unknown factory id");
   return pass(format("%zu unknown factory ids give NULL", ids.size()));
}

Verdict descriptor_fields(Context &c) {
   Session        s(c.library);
   const uint32_t n = s.count();
   if (n == 0)
      fail("get_skill_count() is 0: a plugin must provide at least one skill");
   if (n > host::max_skills)
      fail(format("get_skill_count() is %u, implausibly large", n));
   std::vector<std::string> problems;
   std::set<std::string>    ids;
   for (uint32_t i = 0; i < n; ++i) {
      const segue_descriptor_t *d = s.descriptor(i);
      const std::string         where =
          d != nullptr && d->struct_size >= SEGUE_DESCRIPTOR_SIZE_MIN && d->id != nullptr
                      ? format("skill %u (", i) + quote(d->id) + ")"
                      : format("skill %u", i);
      for (const auto &p : host::descriptor_problems(d, false))
         problems.push_back(where + ": " + p);
      if (d != nullptr && d->struct_size >= SEGUE_DESCRIPTOR_SIZE_MIN && d->id != nullptr &&
          !ids.insert(d->id).second)
         problems.push_back(where + ": duplicate id (ids must be unique within a library)");
   }
   for (uint32_t index : {n, n + 1, n + 100, UINT32_MAX})
      if (s.descriptor(index) != nullptr) {
         problems.push_back(
             format("get_skill_descriptor(%u) with count %u returned non-NULL", index, n));
         break;
      }
   if (!problems.empty())
      fail(join(problems, 3, "; "));
   return pass(format("%u descriptor%s valid, ids unique", n, n == 1 ? "" : "s"));
}

Verdict create_unknown_id(Context &c) {
   Session               s(c.library);
   std::set<std::string> real;
   const uint32_t        n = s.count();
   for (uint32_t i = 0; i < n && i < host::max_skills; ++i)
      if (const auto *d = s.descriptor(i);
          d && d->struct_size >= SEGUE_DESCRIPTOR_SIZE_MIN && d->id)
         real.insert(d->id);
   std::vector<std::string> ids = {"", "org.segue.conformance.no-such-skill"};
   for (const auto &id : real) {
      ids.push_back(id + "x1");
      ids.push_back(id.substr(0, id.size() - 1));
      std::string upper = id;
      std::transform(upper.begin(), upper.end(), upper.begin(), ::toupper);
      ids.push_back(upper);
   }
   for (const auto &id : ids) {
      if (real.count(id))
         continue;
      segue_error_t err{};
      Instance      inst(s.create(id.c_str(), "{}", &err));
      if (inst)
         fail("create(" + quote(id) + ") returned an instance for an unknown skill id");
      if (err.code != SEGUE_ERR_UNSUPPORTED)
         fail("create(" + quote(id) + ") failed with " + status_code_name(err.code) +
              " in the error record; expected SEGUE_ERR_UNSUPPORTED");
      if (err.message[0] == '\0')
         fail("create(" + quote(id) + ") returned NULL without an error message");
   }
   return pass(format("%zu unknown ids rejected with SEGUE_ERR_UNSUPPORTED", ids.size()));
}

Verdict scan_time(Context &c) {
   double best = 1e9;
   for (int round = 0; round < 3; ++round) {
      const auto t0 = std::chrono::steady_clock::now();
      {
         Session        s(c.library);
         const uint32_t n = s.count();
         for (uint32_t i = 0; i < n && i < host::max_skills; ++i)
            (void)s.descriptor(i);
      }
      best = std::min(
          best,
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
   }
   if (best > 100.0)
      return Verdict{Status::warning, format("scan takes %.1f ms (limit 100 ms)", best), ""};
   return pass(format("scan takes %.2f ms (limit 100 ms)", best));
}

Verdict reload(Context &c) {
   uint32_t first_count = 0;
   int      created = 0;
   for (int cycle = 0; cycle < 50; ++cycle) {
      Session        s(c.library);
      const uint32_t n = s.count();
      if (cycle == 0)
         first_count = n;
      else if (n != first_count)
         fail(format("cycle %d: skill count changed from %u to %u after a reload", cycle,
                     first_count, n));
      for (uint32_t i = 0; i < n && i < 64; ++i) {
         const segue_descriptor_t *d = s.descriptor(i);
         if (d == nullptr || d->struct_size < SEGUE_DESCRIPTOR_SIZE_MIN || d->id == nullptr)
            continue;
         segue_error_t err{};
         Instance      inst(s.create(d->id, example_configs(*d).front().c_str(), &err));
         created += inst ? 1 : 0;
      }
   }
   void       *still = dlopen(c.library.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NOLOAD);
   std::string note = still ? " (the library stays mapped after dlclose)" : "";
   if (still)
      dlclose(still);
   return pass(format("50 load/init/create/destroy/deinit/unload cycles, %d instances", created) +
               note);
}

} // namespace

bool run_library_check(const std::string &id, Context &c, Verdict &v) {
   using Body = Verdict (*)(Context &);
   static const std::pair<const char *, Body> bodies[] = {
       {"exports-only-entry", exports_only_entry},
       {"linked-libraries", linked_libraries},
       {"load-rtld-now", load_rtld_now},
       {"entry-version", entry_version},
       {"entry-null-pointers", entry_null_pointers},
       {"init-deinit-refcount", init_deinit_refcount},
       {"query-nonexistent-factory", query_nonexistent_factory},
       {"descriptor-fields", descriptor_fields},
       {"create-unknown-id", create_unknown_id},
       {"scan-time", scan_time},
       {"reload", reload},
   };
   for (const auto &[name, body] : bodies)
      if (id == name) {
         v = body(c);
         return true;
      }
   return false;
}

} // namespace segue::conformance::detail
