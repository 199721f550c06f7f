#include <segue/conformance/elf_exports.hpp>

#include <elf.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace segue::conformance {
namespace {

class Image {
 public:
   explicit Image(const std::string &path) : path_(path) {
      std::ifstream in(path, std::ios::binary);
      if (!in)
         throw std::runtime_error(path + ": cannot open for reading");
      bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
   }

   // A copy of the T at `offset`; throws if it does not fit in the file.
   template <class T> T at(std::uint64_t offset) const {
      if (offset > bytes_.size() || bytes_.size() - offset < sizeof(T))
         fail("truncated (structure at offset " + std::to_string(offset) + " beyond end of file)");
      T value;
      std::memcpy(&value, bytes_.data() + offset, sizeof(T));
      return value;
   }

   // The NUL-terminated string at `offset` inside the string table [base, base + size).
   std::string string(std::uint64_t base, std::uint64_t size, std::uint64_t offset) const {
      if (base > bytes_.size() || size > bytes_.size() - base || offset >= size)
         fail("string table entry out of range");
      const char *begin = bytes_.data() + base + offset;
      const void *nul = std::memchr(begin, '\0', size - offset);
      if (nul == nullptr)
         fail("unterminated string in string table");
      return std::string(begin, static_cast<const char *>(nul));
   }

   std::size_t size() const noexcept { return bytes_.size(); }

   [[noreturn]] void fail(const std::string &what) const {
      throw std::runtime_error(path_ + ": not a valid ELF64 shared library: " + what);
   }

 private:
   std::string       path_;
   std::vector<char> bytes_;
};

} // namespace

DynamicInfo read_dynamic_info(const std::string &path) {
   const Image image(path);
   if (image.size() < sizeof(Elf64_Ehdr))
      image.fail("file too small for an ELF header");
   const auto eh = image.at<Elf64_Ehdr>(0);
   if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0)
      image.fail("no ELF magic");
   if (eh.e_ident[EI_CLASS] != ELFCLASS64)
      image.fail("not a 64-bit ELF file");
   if (eh.e_ident[EI_DATA] != ELFDATA2LSB)
      image.fail("not little-endian");
   if (eh.e_type != ET_DYN)
      image.fail("not a shared object (e_type " + std::to_string(eh.e_type) + ")");
   if (eh.e_shentsize != sizeof(Elf64_Shdr) || eh.e_shnum == 0)
      image.fail("no section headers");

   std::vector<Elf64_Shdr> sections;
   for (unsigned i = 0; i < eh.e_shnum; ++i)
      sections.push_back(image.at<Elf64_Shdr>(eh.e_shoff + std::uint64_t{i} * sizeof(Elf64_Shdr)));

   auto linked_strtab = [&](const Elf64_Shdr &s) -> const Elf64_Shdr & {
      if (s.sh_link >= sections.size() || sections[s.sh_link].sh_type != SHT_STRTAB)
         image.fail("section links to no string table");
      return sections[s.sh_link];
   };

   DynamicInfo info;
   bool        have_dynsym = false;
   for (const auto &s : sections) {
      if (s.sh_type == SHT_DYNSYM) {
         have_dynsym = true;
         if (s.sh_entsize != sizeof(Elf64_Sym))
            image.fail(".dynsym entry size " + std::to_string(s.sh_entsize));
         const auto &strtab = linked_strtab(s);
         const auto  count = s.sh_size / sizeof(Elf64_Sym);
         for (std::uint64_t k = 1; k < count; ++k) { // entry 0 is the null symbol
            const auto sym = image.at<Elf64_Sym>(s.sh_offset + k * sizeof(Elf64_Sym));
            const auto bind = ELF64_ST_BIND(sym.st_info);
            const auto type = ELF64_ST_TYPE(sym.st_info);
            if (sym.st_shndx == SHN_UNDEF)
               continue; // imported, not exported
            if (bind != STB_GLOBAL && bind != STB_WEAK && bind != STB_GNU_UNIQUE)
               continue;
            if (ELF64_ST_VISIBILITY(sym.st_other) != STV_DEFAULT &&
                ELF64_ST_VISIBILITY(sym.st_other) != STV_PROTECTED)
               continue;
            // Version-script node names ("SEGUE_ABI_1") appear as absolute, size-0 objects.
            if (sym.st_shndx == SHN_ABS && sym.st_size == 0 && type == STT_OBJECT)
               continue;
            info.exported.push_back(image.string(strtab.sh_offset, strtab.sh_size, sym.st_name));
         }
      } else if (s.sh_type == SHT_DYNAMIC) {
         const auto &strtab = linked_strtab(s);
         const auto  count = s.sh_size / sizeof(Elf64_Dyn);
         for (std::uint64_t k = 0; k < count; ++k) {
            const auto dyn = image.at<Elf64_Dyn>(s.sh_offset + k * sizeof(Elf64_Dyn));
            if (dyn.d_tag == DT_NULL)
               break;
            if (dyn.d_tag == DT_NEEDED)
               info.needed.push_back(
                   image.string(strtab.sh_offset, strtab.sh_size, dyn.d_un.d_val));
         }
      }
   }
   if (!have_dynsym)
      image.fail("no .dynsym section (nothing is exported)");
   return info;
}

} // namespace segue::conformance
