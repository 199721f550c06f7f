// segue-check-child: the child side of the suite (see child.hpp).
#include <segue/conformance/child.hpp>

#include "check_bodies.hpp"

#include <segue/conformance/checks.hpp>
#include <segue/host/skill_info.hpp>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

namespace segue::conformance {
namespace {

void write_line(int fd, const nlohmann::json &j) {
   const std::string line = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
   std::size_t       done = 0;
   while (done < line.size()) {
      const ssize_t n = ::write(fd, line.data() + done, line.size() - done);
      if (n <= 0)
         return;
      done += static_cast<std::size_t>(n);
   }
}

detail::Verdict run(const CheckInfo &check, detail::Context &context) {
   detail::Verdict v;
   try {
      const bool found = check.scope == Scope::library
                             ? detail::run_library_check(check.id, context, v)
                             : detail::run_skill_check(check.id, context, v);
      if (!found)
         v = {Status::skipped, "not implemented in this checker", ""};
   } catch (const detail::Verdict &thrown) {
      v = thrown;
   } catch (const std::exception &e) {
      v = {Status::failed, std::string("unexpected error while checking: ") + e.what(), ""};
   }
   return v;
}

} // namespace

int check_one_main(int argc, const char *const *argv) {
   detail::Context context;
   std::string     check_id;
   bool            enumerate = false;
   int             fd = 1;
   for (int i = 0; i < argc; ++i) {
      const std::string a = argv[i];
      auto              next = [&]() -> std::string {
         if (i + 1 >= argc) {
            std::fprintf(stderr, "segue-check-child: %s needs a value\n", a.c_str());
            std::exit(2);
         }
         return argv[++i];
      };
      if (a == "--library")
         context.library = next();
      else if (a == "--check")
         check_id = next();
      else if (a == "--skill")
         context.skill = next();
      else if (a == "--result-fd")
         fd = std::atoi(next().c_str());
      else if (a == "--budget-us")
         context.budget_us = std::atof(next().c_str());
      else if (a == "--seed")
         context.seed = std::strtoull(next().c_str(), nullptr, 10);
      else if (a == "--config")
         detail::set_config_override(next());
      else if (a == "--enumerate")
         enumerate = true;
      else {
         std::fprintf(stderr, "segue-check-child: unknown argument '%s'\n", a.c_str());
         return 2;
      }
   }
   if (context.library.empty() || (!enumerate && check_id.empty())) {
      std::fprintf(stderr, "usage: segue-check-child --library PATH (--check ID [--skill ID] | "
                           "--enumerate) [--result-fd N]\n");
      return 2;
   }
   context.library = std::filesystem::absolute(context.library).string();

   if (enumerate) {
      nlohmann::json out;
      try {
         detail::Session s(context.library);
         out["skills"] = nlohmann::json::array();
         const uint32_t n = s.count();
         for (uint32_t i = 0; i < n && i < host::max_skills; ++i) {
            const segue_descriptor_t *d = s.descriptor(i);
            if (d != nullptr && d->struct_size >= SEGUE_DESCRIPTOR_SIZE_MIN && d->id != nullptr)
               out["skills"].push_back(d->id);
         }
      } catch (const detail::Verdict &v) {
         out["error"] = v.reason;
      } catch (const std::exception &e) {
         out["error"] = e.what();
      }
      write_line(fd, out);
      return 0;
   }

   const CheckInfo *check = find_check(check_id);
   if (check == nullptr) {
      std::fprintf(stderr, "segue-check-child: unknown check '%s'\n", check_id.c_str());
      return 2;
   }
   const auto      t0 = std::chrono::steady_clock::now();
   detail::Verdict v = run(*check, context);
   nlohmann::json  out{
       {"check", check->id},
       {"skill", context.skill},
       {"status", status_name(v.status)},
       {"reason", v.reason},
       {"hint", v.hint},
       {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
   if (!context.extra.is_null())
      out["extra"] = context.extra;
   write_line(fd, out);
   return 0;
}

} // namespace segue::conformance
