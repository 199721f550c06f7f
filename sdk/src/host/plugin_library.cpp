#include "plugin_library.hpp"

#include <fmt/format.h>

#include <array>
#include <cstring>
#include <fstream>

namespace segue::host {
namespace {

// Cheap check before dlopen: an ELF shared object (ET_DYN). Keeps dlopen from being asked to map
// text files, archives or executables, and gives a clearer reason than dlerror.
void prescreen_elf(const std::string &path) {
   std::ifstream file(path, std::ios::binary);
   if (!file)
      throw LoadRejected{"not a shared library: cannot open the file"};
   std::array<unsigned char, 18> header{};
   file.read(reinterpret_cast<char *>(header.data()), header.size());
   if (file.gcount() < static_cast<std::streamsize>(header.size()) || header[0] != 0x7f ||
       header[1] != 'E' || header[2] != 'L' || header[3] != 'F')
      throw LoadRejected{"not a shared library: no ELF header"};
   // e_type (offset 16) in the file's byte order (EI_DATA at offset 5: 1 little, 2 big).
   const unsigned type =
       header[5] == 2 ? (header[16] << 8 | header[17]) : (header[17] << 8 | header[16]);
   if (type != 3 /* ET_DYN */)
      throw LoadRejected{fmt::format("not a shared library: ELF type {} ({})", type,
                                     type == 1   ? "relocatable object"
                                     : type == 2 ? "executable"
                                     : type == 4 ? "core dump"
                                                 : "unknown")};
}

std::string version_string(const segue_version_t &v) {
   return fmt::format("{}.{}.{}", v.major, v.minor, v.revision);
}

} // namespace

LoaderFailure explain_loader_failure(std::string_view message) {
   // Boost.DLL 1.74 reports "boost::dll::shared_library::load() failed (dlerror system message:
   // X): <errno text>"; X is what a user can act on.
   std::string                text(message);
   constexpr std::string_view marker = "dlerror system message: ";
   if (const auto pos = text.find(marker); pos != std::string::npos) {
      text.erase(0, pos + marker.size());
      if (const auto end = text.rfind("): "); end != std::string::npos)
         text.erase(end);
      else if (!text.empty() && text.back() == ')')
         text.pop_back();
   }
   LoaderFailure f{text, ""};
   const auto    has = [&](std::string_view s) { return text.find(s) != std::string::npos; };
   if (const auto pos = text.find(": cannot open shared object file"); pos != std::string::npos)
      f.hint = fmt::format("a library it needs, {}, is on no loader path: install it, link it "
                           "statically, or give the plugin an RPATH to it ('$ORIGIN' when it "
                           "lies beside the plugin)",
                           text.substr(0, pos));
   else if (has("undefined symbol: "))
      f.hint =
          "the symbol is defined by no library loaded with the plugin: link with "
          "-Wl,--no-undefined to catch this at build time (segue_add_skill_plugin does); if it "
          "was linked that way, a library it needs differs here from the one it was built "
          "against";
   else if (has("version `") && has("' not found"))
      f.hint = "built against a newer library than this machine has: rebuild it on the oldest "
               "system it must run on";
   else if (has("wrong ELF class") || has("ELF file data encoding") || has("ELF file OS ABI"))
      f.hint = "built for another architecture or word size: rebuild it for this machine";
   return f;
}

PluginLibrary::PluginLibrary(const std::string &path) : path_(path) {
   prescreen_elf(path_);
   try {
      library_.load(boost::dll::fs::path(path_),
                    boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
   } catch (const std::exception &e) {
      const auto f = explain_loader_failure(e.what());
      throw LoadRejected{"load error: " + f.reason + (f.hint.empty() ? "" : "; hint: " + f.hint)};
   }
   if (!library_.has(SEGUE_ENTRY_SYMBOL))
      throw LoadRejected{"no entry symbol: '" SEGUE_ENTRY_SYMBOL
                         "' is not exported (not a Segue plugin, or not built with "
                         "SEGUE_EXPORT_SKILLS / SEGUE_EXPORT)"};
   entry_ = &library_.get<const segue_entry_t>(SEGUE_ENTRY_SYMBOL);

   // abi_version is the first field in every major version: read it before anything else.
   const segue_version_t plugin_version = entry_->abi_version;
   const segue_version_t host_version = SEGUE_ABI_VERSION_INIT;
   if (!segue_version_is_compatible(plugin_version))
      throw LoadRejected{fmt::format(
          "ABI major mismatch: the library is built for Segue ABI {}, this host implements ABI "
          "{} (major versions must be equal; rebuild the plugin against this SDK)",
          version_string(plugin_version), version_string(host_version))};
   if (entry_->init == nullptr || entry_->deinit == nullptr || entry_->get_factory == nullptr)
      throw LoadRejected{"invalid entry: segue_entry has a NULL function pointer"};

   if (!entry_->init(path_.c_str()))
      throw LoadRejected{"the library's init() returned false"};
   initialised_ = true;
   factory_ =
       static_cast<const segue_skill_factory_t *>(entry_->get_factory(SEGUE_SKILL_FACTORY_ID));
   if (factory_ == nullptr) {
      entry_->deinit();
      initialised_ = false;
      throw LoadRejected{"invalid entry: no skill factory ('" SEGUE_SKILL_FACTORY_ID "')"};
   }
   if (factory_->get_skill_count == nullptr || factory_->get_skill_descriptor == nullptr ||
       factory_->create == nullptr) {
      entry_->deinit();
      initialised_ = false;
      throw LoadRejected{"invalid descriptor: the skill factory has a NULL function pointer"};
   }
}

PluginLibrary::~PluginLibrary() {
   if (initialised_)
      entry_->deinit();
   // library_ unloads in its own destructor, after deinit.
}

} // namespace segue::host
