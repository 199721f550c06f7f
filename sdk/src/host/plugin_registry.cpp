#include <segue/host/plugin_registry.hpp>

#include "plugin_library.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <system_error>

#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace segue::host {
namespace {

#ifndef SEGUE_VERSION_STRING
#define SEGUE_VERSION_STRING "0.0.0"
#endif
// Set by sdk/src/host/CMakeLists.txt: the install folder of the bundled plugins, the same folder
// relative to the install folder of programs, the build tree and its plugin folder.
#if !defined(SEGUE_INSTALL_PLUGIN_DIR) || !defined(SEGUE_PLUGIN_DIR_FROM_BINDIR) ||                \
    !defined(SEGUE_BUILD_DIR) || !defined(SEGUE_BUILD_PLUGIN_DIR)
#error "the plugin folders are set by the build (sdk/src/host/CMakeLists.txt)"
#endif

const void *SEGUE_ABI host_get_extension(const segue_host_t *, const char *) {
   return nullptr;
}

// The host record every instance receives (no host extensions yet).
const segue_host_t host_record = {SEGUE_ABI_VERSION_INIT, nullptr, "segue", SEGUE_VERSION_STRING,
                                  &host_get_extension};

bool looks_like_library(const fs::path &p) {
   const std::string name = p.filename().string();
   return name.size() > 3 && (name.ends_with(".so") || name.find(".so.") != std::string::npos);
}

std::vector<std::string> split_path_list(const char *text) {
   std::vector<std::string> out;
   if (text == nullptr)
      return out;
   std::string_view rest(text);
   while (true) {
      const auto        colon = rest.find(':');
      const std::string item(rest.substr(0, colon));
      if (!item.empty())
         out.push_back(item);
      if (colon == std::string_view::npos)
         break;
      rest.remove_prefix(colon + 1);
   }
   return out;
}

// Why loading `file` could run code someone else wrote, or "" when it is safe: the file and every
// folder above it must be owned by root or by us, and writable neither by every user nor by a
// group other than root's (a folder writable by them is fine with the sticky bit, as /tmp).
std::string unsafe_reason(const fs::path &file) {
   const uid_t me = ::geteuid();
   fs::path    p = file;
   for (bool is_file = true;; is_file = false) {
      struct stat st {};
      if (::stat(p.c_str(), &st) != 0)
         return {};
      const bool owner_ok = st.st_uid == 0 || st.st_uid == me;
      const bool others_write = (st.st_mode & S_IWOTH) != 0;
      const bool group_write = (st.st_mode & S_IWGRP) != 0 && st.st_gid != 0;
      const bool sticky = (st.st_mode & S_ISVTX) != 0;
      if (!owner_ok)
         return fmt::format("unsafe plugin path: {} is owned by uid {}, neither root nor you",
                            p.string(), st.st_uid);
      if (others_write && (is_file || !sticky))
         return fmt::format("unsafe plugin path: {} is writable by every user", p.string());
      if (group_write && (is_file || !sticky))
         return fmt::format("unsafe plugin path: {} is writable by group {} (not root's)",
                            p.string(), st.st_gid);
      if (!p.has_parent_path() || p.parent_path() == p)
         return {};
      p = p.parent_path();
   }
}

struct Candidate {
   std::string path;          // absolute and canonical (symbolic links resolved)
   std::string found_at;      // absolute, as found: the folder entry or the name given
   bool        explicit_file; // given by name (not found by a directory scan)
};

// The policy applies to the place a library was found as well as to what it resolves to: a
// symbolic link in a folder others can write could be pointed anywhere.
std::string unsafe_candidate(const Candidate &c) {
   if (std::string why = unsafe_reason(fs::path(c.found_at).parent_path()); !why.empty())
      return why;
   return unsafe_reason(c.path);
}

} // namespace

struct PluginRegistry::Loaded {
   std::mutex                                                  mutex;
   std::map<std::string, std::shared_ptr<const PluginLibrary>> by_path;
};

PluginRegistry::PluginRegistry() : loaded_(std::make_unique<Loaded>()) {}
PluginRegistry::PluginRegistry(PluginRegistry &&) noexcept = default;
PluginRegistry &PluginRegistry::operator=(PluginRegistry &&) noexcept = default;
PluginRegistry::~PluginRegistry() = default;

namespace {

CodeLocation &code_location() {
   static CodeLocation location;
   return location;
}

// The running host code (the program, or the file set_code_location() named), canonical ("" when
// /proc is not mounted).
fs::path running_program() {
   std::error_code ec;
   const auto     &location = code_location();
   const fs::path  exe = fs::canonical(
        location.file.empty() ? fs::path("/proc/self/exe") : fs::path(location.file), ec);
   return ec ? fs::path() : exe;
}

fs::path plugin_dir_from_program() {
   const auto &location = code_location();
   return location.file.empty() ? fs::path(SEGUE_PLUGIN_DIR_FROM_BINDIR)
                                : fs::path(location.plugin_dir_from_folder);
}

bool is_inside(const fs::path &file, const fs::path &folder) {
   std::error_code ec;
   const fs::path  root = fs::weakly_canonical(folder, ec);
   if (ec || root.empty())
      return false;
   const auto [end, _] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
   return end == root.end();
}

} // namespace

fs::path installed_plugin_dir() {
   const fs::path program = running_program();
   return program.empty() ? fs::path()
                          : (program.parent_path() / plugin_dir_from_program()).lexically_normal();
}

void set_code_location(CodeLocation location) {
   code_location() = std::move(location);
}

nlohmann::json PluginRegistry::to_json() const {
   nlohmann::json out;
   out["search_path"] = searched_;
   out["skills"] = nlohmann::json::array();
   for (const auto &s : skills_) {
      nlohmann::json channels = nlohmann::json::array();
      for (const auto &c : s.channels)
         channels.push_back({{"name", c.name},
                             {"geometry", geometry_name(c.geometry)},
                             {"dim", c.dim == 0 ? nlohmann::json(nullptr) : nlohmann::json(c.dim)},
                             {"level", level_name(c.level)}});
      // The config's JSON Schema as the plugin declares it (checked to be an object when the
      // library was scanned), null when it declares none.
      nlohmann::json schema = nullptr;
      if (!s.config_schema.empty())
         schema = nlohmann::json::parse(s.config_schema, nullptr, false);
      if (schema.is_discarded())
         schema = nullptr;
      out["skills"].push_back({{"id", s.id},
                               {"name", s.name},
                               {"version", s.version},
                               {"vendor", s.vendor},
                               {"description", s.description},
                               {"library", s.library_path},
                               {"channels", channels},
                               {"config_schema", schema}});
   }
   out["rejected"] = nlohmann::json::array();
   for (const auto &r : rejected_)
      out["rejected"].push_back({{"library", r.library_path}, {"reason", r.reason}});
   return out;
}

std::vector<std::string> PluginRegistry::search_path(const DiscoverOptions &options) {
   std::vector<std::string> out = options.paths;
   if (options.use_env)
      for (auto &p : split_path_list(std::getenv("SEGUE_PLUGIN_PATH")))
         out.push_back(p);
   const fs::path program = running_program();
   const bool     in_build_tree = !program.empty() && is_inside(program, SEGUE_BUILD_DIR);
   if (options.use_install_dir) {
      // An installed program finds the plugins of its own prefix wherever the prefix was moved
      // (<prefix>/bin/segue → <prefix>/lib/segue/plugins); then the configured install folder,
      // for programs of users linked against the SDK installed there.
      if (!program.empty() && !in_build_tree)
         out.push_back(
             (program.parent_path() / plugin_dir_from_program()).lexically_normal().string());
      out.emplace_back(SEGUE_INSTALL_PLUGIN_DIR);
   }
   // The build tree's plugins only for programs of that build tree: an installed copy must work
   // (and must not load stale plugins) when the build tree is gone or rebuilt.
   if (options.use_build_dir && in_build_tree)
      out.emplace_back(SEGUE_BUILD_PLUGIN_DIR);
   // Each folder once, absolute (a relative entry resolves against the working directory, and is
   // printed resolved), first place kept (the install folder may be the configured one).
   std::vector<std::string> unique;
   for (auto &entry : out) {
      std::error_code   ec;
      const fs::path    absolute = fs::absolute(entry, ec);
      const std::string p = ec ? entry : absolute.lexically_normal().string();
      if (std::find(unique.begin(), unique.end(), p) == unique.end())
         unique.push_back(p);
   }
   return unique;
}

PluginRegistry PluginRegistry::discover(const std::vector<std::string> &extra_paths) {
   DiscoverOptions options;
   options.paths = extra_paths;
   return discover(options);
}

namespace {

// The library files of the search path in search order; every path made absolute and canonical
// so the same file reached twice (symlink, repeated entry) is loaded once. A missing path among
// the first `explicit_count` (given by the caller) is a rejection; missing folders from
// SEGUE_PLUGIN_PATH and the defaults are skipped silently.
std::vector<Candidate> collect_candidates(const std::vector<std::string> &searched,
                                          std::size_t                     explicit_count,
                                          std::vector<Rejection>         &rejected) {
   std::vector<Candidate> candidates;
   std::set<std::string>  seen;
   auto                   add = [&](const fs::path &p, bool explicit_file) {
      std::error_code   ec;
      fs::path          canonical = fs::canonical(p, ec);
      const std::string key = ec ? fs::absolute(p).lexically_normal().string() : canonical.string();
      if (seen.insert(key).second)
         candidates.push_back({key, fs::absolute(p).lexically_normal().string(), explicit_file});
   };
   for (std::size_t i = 0; i < searched.size(); ++i) {
      const fs::path  entry(searched[i]);
      std::error_code ec;
      if (fs::is_directory(entry, ec)) {
         std::vector<fs::path> files;
         for (const auto &item : fs::directory_iterator(entry, ec)) {
            std::error_code type_ec;
            if (item.is_regular_file(type_ec) && looks_like_library(item.path()))
               files.push_back(item.path());
         }
         std::sort(files.begin(), files.end());
         for (const auto &f : files)
            add(f, false);
      } else if (fs::exists(entry, ec)) {
         add(entry, true);
      } else if (i < explicit_count) {
         rejected.push_back(
             {fs::absolute(entry).lexically_normal().string(), "no such file or directory"});
      }
   }
   return candidates;
}

// Why a scanned library is refused for an id an earlier library (`provider`: skill id -> library
// path) already provides; "" when it is not.
std::string duplicate_reason(const ScanResult                         &scan,
                             const std::string                        &path,
                             const std::map<std::string, std::string> &provider) {
   for (const auto &info : scan.skills)
      if (auto it = provider.find(info.id); it != provider.end())
         return fmt::format("duplicate skill id '{}': already provided by {} (this "
                            "library, {}, is ignored)",
                            info.id, it->second, path);
   return {};
}

bool unsafe_plugins_allowed(const DiscoverOptions &options) {
   const char *allow_env = std::getenv("SEGUE_ALLOW_UNSAFE_PLUGINS");
   return options.allow_unsafe || (allow_env && std::string_view(allow_env) == "1");
}

} // namespace

PluginRegistry PluginRegistry::discover(const DiscoverOptions &options) {
   PluginRegistry registry;
   registry.searched_ = search_path(options);
   const std::vector<Candidate> candidates =
       collect_candidates(registry.searched_, options.paths.size(), registry.rejected_);

   // Load and check each candidate; first library to provide an id wins.
   std::map<std::string, std::string> provider; // skill id -> library path
   const bool                         allow_unsafe = unsafe_plugins_allowed(options);
   const bool                         in_process = options.scan.scanner.empty();
   ScanCache                          cache(in_process ? std::string() : options.scan.cache_file);
   for (const auto &candidate : candidates) {
      const std::string &path = candidate.path;
      if (!allow_unsafe) {
         if (std::string why = unsafe_candidate(candidate); !why.empty()) {
            registry.rejected_.push_back(
                {path, why + " (refused; pass --allow-unsafe-plugins or set "
                             "SEGUE_ALLOW_UNSAFE_PLUGINS=1 to load it anyway)"});
            continue;
         }
      }
      std::shared_ptr<const PluginLibrary> library;
      const ScanResult                     scan =
          in_process ? scan_in_process(path, &library) : cache.scan(path, options.scan);
      if (!scan.rejection.empty()) {
         registry.rejected_.push_back({path, scan.rejection, scan.ids});
         continue;
      }
      if (std::string problem = duplicate_reason(scan, path, provider); !problem.empty()) {
         std::vector<std::string> ids;
         for (const auto &info : scan.skills)
            ids.push_back(info.id);
         registry.rejected_.push_back({path, problem, ids});
         continue; // `library` is released: deinit + unload
      }
      for (const auto &info : scan.skills) {
         provider.emplace(info.id, path);
         registry.skills_.push_back(info);
      }
      if (library)
         registry.loaded_->by_path.emplace(path, std::move(library));
   }
   cache.save();
   return registry;
}

const SkillInfo *PluginRegistry::find(std::string_view id) const noexcept {
   for (const auto &s : skills_)
      if (s.id == id)
         return &s;
   return nullptr;
}

std::string PluginRegistry::not_found_message(std::string_view id) const {
   // A rejected library that would have provided the id (its scan saw it), else those whose ids
   // are unknown (the scan did not get that far): the user's real problem is there.
   std::vector<const Rejection *> saw, unknown;
   for (const auto &r : rejected_) {
      if (std::find(r.skill_ids.begin(), r.skill_ids.end(), id) != r.skill_ids.end())
         saw.push_back(&r);
      else if (r.skill_ids.empty())
         unknown.push_back(&r);
   }
   if (!saw.empty())
      return fmt::format(
          "no skill '{}' was found: the library that provides it, {}, was rejected: {}", id,
          saw.front()->library_path, saw.front()->reason);
   std::vector<std::string> ids;
   for (const auto &s : skills_)
      ids.push_back(s.id);
   const std::string suggestion = did_you_mean(id, ids);
   std::string       text =
       suggestion.empty()
                 ? fmt::format("no skill '{}' was found (run 'segue plugins' to list the skills "
                                     "on the search path)",
                               id)
                 : fmt::format("no skill '{}' was found; did you mean '{}'?", id, suggestion);
   // At most three, each with its reason: enough to see the cause without drowning the line.
   for (std::size_t i = 0; i < unknown.size() && i < 3; ++i)
      text += fmt::format("{} {} ({})", i == 0 ? "; rejected libraries that may provide it:" : ";",
                          unknown[i]->library_path, unknown[i]->reason);
   if (unknown.size() > 3)
      text += fmt::format(" and {} more", unknown.size() - 3);
   return text;
}

std::unique_ptr<SkillInstance> PluginRegistry::create(std::string_view   id,
                                                      const std::string &config_json) const {
   std::size_t index = skills_.size();
   for (std::size_t i = 0; i < skills_.size(); ++i)
      if (skills_[i].id == id)
         index = i;
   if (index == skills_.size())
      throw SkillNotFoundError(not_found_message(id));
   const SkillInfo                     &factory_info = skills_[index];
   std::shared_ptr<const PluginLibrary> library;
   {
      // Loaded into this process on first use: only the libraries a task uses run code here.
      const std::lock_guard lock(loaded_->mutex);
      auto                 &slot = loaded_->by_path[factory_info.library_path];
      if (!slot) {
         const PluginCallScope call(factory_info.id.c_str(), "load");
         try {
            slot = std::make_shared<const PluginLibrary>(factory_info.library_path);
         } catch (const LoadRejected &r) {
            loaded_->by_path.erase(factory_info.library_path);
            throw PluginError(
                fmt::format("{} ({}): {}", factory_info.id, factory_info.library_path, r.reason));
         }
      }
      library = slot;
   }
   const auto &factory = library->factory();

   segue_error_t        err{};
   const std::string    id_string(id);
   const segue_skill_t *raw = nullptr;
   {
      const PluginCallScope call(factory_info.id.c_str(), "create");
      raw = factory.create(&factory, &host_record, id_string.c_str(), config_json.c_str(), &err);
   }
   err.message[sizeof err.message - 1] = '\0';
   if (raw == nullptr) {
      std::string message = err.message[0] != '\0'
                                ? std::string(err.message)
                                : fmt::format("create failed with status {}", err.code);
      if (err.code == SEGUE_ERR_INVALID_CONFIG)
         throw ConfigError(fmt::format("{}: {}", factory_info.id, message));
      throw PluginError(fmt::format("{} ({}): {}", factory_info.id, library->path(), message));
   }

   // The instance must honour the ABI before the host uses it.
   auto broken = [&](const std::string &why) {
      if (raw->destroy != nullptr) {
         const PluginCallScope call(factory_info.id.c_str(), "destroy");
         raw->destroy(raw);
      }
      return PluginError(fmt::format("{} ({}): created an invalid instance: {}", factory_info.id,
                                     library->path(), why));
   };
   if (raw->evaluate == nullptr || raw->reset == nullptr || raw->get_extension == nullptr ||
       raw->destroy == nullptr)
      throw broken("NULL function pointer in the instance table");
   if (std::string why = check_descriptor(raw->descriptor, true); !why.empty())
      throw broken(why);
   SkillInfo info = to_skill_info(raw->descriptor, library->path());
   if (const auto problems = instance_problems(info, factory_info); !problems.empty())
      throw broken(problems.front());
   return std::unique_ptr<SkillInstance>(new SkillInstance(library, raw, std::move(info)));
}

} // namespace segue::host
