// Scanning a library for its skills: in this process (scan_in_process, the scanner child's side)
// or in a child process (ScanCache::scan), with the cache of scan results (plugin_scan.hpp).
#include "plugin_library.hpp"

#include <segue/host/child_process.hpp>

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <signal.h>
#include <sstream>
#include <system_error>

#include <sys/stat.h>
#include <unistd.h>

#ifndef SEGUE_VERSION_STRING
#define SEGUE_VERSION_STRING "0.0.0"
#endif

namespace fs = std::filesystem;

namespace segue::host {
namespace {

ScanOptions &default_options() {
   static ScanOptions options;
   return options;
}

// Cache entries are valid for one host build and one ABI (what a scan checks depends on both).
std::string cache_stamp() {
   return fmt::format("segue {} abi {}.{}", SEGUE_VERSION_STRING, SEGUE_ABI_VERSION_MAJOR,
                      SEGUE_ABI_VERSION_MINOR);
}

nlohmann::json result_to_json(const ScanResult &r) {
   if (!r.rejection.empty())
      return {{"rejected", r.rejection}, {"ids", r.ids}};
   nlohmann::json skills = nlohmann::json::array();
   for (const auto &s : r.skills)
      skills.push_back(skill_to_json(s));
   return {{"skills", skills}};
}

ScanResult result_from_json(const nlohmann::json &j, const std::string &path) {
   ScanResult r;
   if (j.contains("rejected")) {
      r.rejection = j.at("rejected").get<std::string>();
      r.ids = j.at("ids").get<std::vector<std::string>>();
      return r;
   }
   for (const auto &s : j.at("skills"))
      r.skills.push_back(skill_from_json(s, path));
   return r;
}

// Why a scanner child gave no report: what killed it, in a user's words.
std::string failure_text(const ChildOutcome &o, double timeout) {
   const std::string output = o.last_output.empty() ? "" : "; last output: " + o.last_output;
   if (o.timed_out && o.memory_grew())
      return fmt::format("hung while loading: no answer within {:g} s (killed) while its memory "
                         "grew ({:.0f} MiB, {:.0f} MiB more in the second half){}",
                         timeout, static_cast<double>(o.peak_rss_bytes) / (1 << 20),
                         static_cast<double>(o.late_growth_bytes) / (1 << 20), output);
   if (o.timed_out)
      return fmt::format("hung while loading: no answer within {:g} s (killed){}", timeout, output);
   if (o.signal != 0)
      return fmt::format("{} while loading: {}{}", o.signal == SIGABRT ? "aborted" : "crashed",
                         signal_text(o.signal), output);
   if (o.exit_code == 127)
      return "could not execute the plugin scanner";
   return fmt::format("exited with status {} while loading (the library called exit()?){}",
                      o.exit_code, output);
}

// The identity a cache entry is valid for: a rebuilt, replaced or touched file is scanned again.
nlohmann::json file_identity(const std::string &path) {
   struct stat st {};
   if (::stat(path.c_str(), &st) != 0)
      return nullptr;
   return {
       {"size", static_cast<long long>(st.st_size)},
       {"mtime_ns", static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec},
       {"ctime_ns", static_cast<long long>(st.st_ctim.tv_sec) * 1000000000LL + st.st_ctim.tv_nsec},
       {"inode", static_cast<unsigned long long>(st.st_ino)},
       {"device", static_cast<unsigned long long>(st.st_dev)}};
}

} // namespace

nlohmann::json skill_to_json(const SkillInfo &s) {
   nlohmann::json channels = nlohmann::json::array();
   for (const auto &c : s.channels)
      channels.push_back({{"name", c.name},
                          {"geometry", static_cast<int>(c.geometry)},
                          {"dim", c.dim},
                          {"level", static_cast<int>(c.level)}});
   return {{"id", s.id},
           {"name", s.name},
           {"version", s.version},
           {"vendor", s.vendor},
           {"description", s.description},
           {"config_schema", s.config_schema},
           {"url", s.url},
           {"keywords", s.keywords},
           {"channels", channels}};
}

SkillInfo skill_from_json(const nlohmann::json &j, const std::string &path) {
   SkillInfo s;
   s.id = j.at("id").get<std::string>();
   s.name = j.at("name").get<std::string>();
   s.version = j.at("version").get<std::string>();
   s.vendor = j.at("vendor").get<std::string>();
   s.description = j.at("description").get<std::string>();
   s.config_schema = j.at("config_schema").get<std::string>();
   s.url = j.at("url").get<std::string>();
   s.keywords = j.at("keywords").get<std::vector<std::string>>();
   for (const auto &c : j.at("channels")) {
      ChannelInfo info;
      info.name = c.at("name").get<std::string>();
      info.geometry = static_cast<segue_geometry_t>(c.at("geometry").get<int>());
      info.dim = c.at("dim").get<int>();
      info.level = static_cast<segue_level_t>(c.at("level").get<int>());
      s.channels.push_back(std::move(info));
   }
   s.library_path = path;
   return s;
}

const ScanOptions &default_scan_options() {
   return default_options();
}

void set_default_scan_options(ScanOptions options) {
   default_options() = std::move(options);
}

std::string default_scan_cache_file() {
   const char *xdg = std::getenv("XDG_CACHE_HOME");
   if (xdg != nullptr && xdg[0] == '/')
      return (fs::path(xdg) / "segue" / "plugin-scan.json").string();
   const char *home = std::getenv("HOME");
   if (home != nullptr && home[0] == '/')
      return (fs::path(home) / ".cache" / "segue" / "plugin-scan.json").string();
   return "";
}

ScanResult scan_in_process(const std::string &path, std::shared_ptr<const PluginLibrary> *keep) {
   ScanResult result;
   try {
      auto           library = std::make_shared<const PluginLibrary>(path);
      const auto    &factory = library->factory();
      const uint32_t count = factory.get_skill_count(&factory);
      if (count == 0)
         result.rejection = "invalid descriptor: the library contains no skills";
      else if (count > max_skills)
         result.rejection = fmt::format("invalid descriptor: implausible skill count {}", count);
      std::set<std::string> ids;
      for (uint32_t i = 0; i < count && result.rejection.empty(); ++i) {
         const segue_descriptor_t *d = factory.get_skill_descriptor(&factory, i);
         if (std::string why = check_descriptor(d, false); !why.empty()) {
            result.rejection = fmt::format("invalid descriptor (skill {}): {}", i, why);
            break;
         }
         SkillInfo info = to_skill_info(d, path);
         if (!ids.insert(info.id).second)
            result.rejection = fmt::format("duplicate skill id '{}' within the library", info.id);
         result.skills.push_back(std::move(info));
      }
      if (!result.rejection.empty()) {
         for (const auto &s : result.skills)
            result.ids.push_back(s.id);
         result.skills.clear();
      } else if (keep != nullptr) {
         *keep = std::move(library);
      }
   } catch (const LoadRejected &r) {
      result.rejection = r.reason;
   } catch (const std::exception &e) {
      result.rejection = fmt::format("load error: {}", e.what());
   }
   return result;
}

int scan_library_main(const char *library, int result_fd) {
   const ScanResult  result = scan_in_process(library, nullptr);
   const std::string line =
       result_to_json(result).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
   std::size_t done = 0;
   while (done < line.size()) {
      const ssize_t n = ::write(result_fd, line.data() + done, line.size() - done);
      if (n < 0 && errno == EINTR)
         continue;
      if (n <= 0)
         return 1;
      done += static_cast<std::size_t>(n);
   }
   return 0;
}

ScanCache::ScanCache(std::string file)
    : file_(std::move(file)), entries_(nlohmann::json::object()) {
   if (file_.empty())
      return;
   std::ifstream in(file_);
   if (!in)
      return;
   const auto j = nlohmann::json::parse(in, nullptr, false);
   if (j.is_object() && j.value("stamp", "") == cache_stamp() && j.contains("entries") &&
       j["entries"].is_object())
      entries_ = j["entries"];
   else
      changed_ = true; // corrupt or from another host: rewritten
}

ScanResult ScanCache::scan(const std::string &path, const ScanOptions &options) {
   const nlohmann::json identity = file_identity(path);
   if (!file_.empty() && !identity.is_null())
      if (auto it = entries_.find(path); it != entries_.end() && it->is_object()) {
         try {
            if (it->value("identity", nlohmann::json()) == identity)
               return result_from_json(it->at("result"), path);
         } catch (const nlohmann::json::exception &) {
         } // a corrupt entry: scanned again and replaced
      }
   std::vector<std::string> args = options.scanner;
   args.push_back(path);
   const ChildOutcome outcome = run_child(args, {options.timeout_seconds, "", 0});
   ScanResult         result;
   bool               cacheable = false;
   if (outcome.verdict.is_object()) {
      try {
         result = result_from_json(outcome.verdict, path);
         cacheable = true;
      } catch (const nlohmann::json::exception &) {
         result = {};
         result.rejection = "the plugin scanner's report is malformed";
      }
      if (outcome.signal != 0) { // the report came, then unloading crashed
         result.skills.clear();
         result.rejection = fmt::format("crashed while unloading: {}", signal_text(outcome.signal));
      }
   } else {
      result.rejection = failure_text(outcome, options.timeout_seconds);
      // A hang may be the machine's load, and a missing scanner the installation's: scanned again.
      cacheable = !outcome.timed_out && outcome.exit_code != 127;
   }
   if (cacheable && !file_.empty() && !identity.is_null()) {
      entries_[path] = {{"identity", identity}, {"result", result_to_json(result)}};
      changed_ = true;
   }
   return result;
}

void ScanCache::save() {
   if (file_.empty() || !changed_)
      return;
   // Entries of files that are gone are dropped.
   for (auto it = entries_.begin(); it != entries_.end();) {
      std::error_code ec;
      if (!fs::exists(it.key(), ec))
         it = entries_.erase(it);
      else
         ++it;
   }
   std::error_code ec;
   const fs::path  target(file_);
   fs::create_directories(target.parent_path(), ec);
   std::string temp = (target.parent_path() / ".plugin-scan.XXXXXX").string();
   const int   fd = ::mkstemp(temp.data());
   if (fd < 0)
      return;
   const std::string text = nlohmann::json{{"stamp", cache_stamp()}, {"entries", entries_}}.dump(
                                1, ' ', false, nlohmann::json::error_handler_t::replace) +
                            "\n";
   bool ok = true;
   for (std::size_t done = 0; ok && done < text.size();) {
      const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR)
         continue;
      ok = n > 0;
      done += ok ? static_cast<std::size_t>(n) : 0;
   }
   ok = ::close(fd) == 0 && ok;
   if (!ok || ::rename(temp.c_str(), file_.c_str()) != 0)
      ::unlink(temp.c_str());
   changed_ = false;
}

} // namespace segue::host
