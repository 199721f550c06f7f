// A fresh temporary folder per test, removed afterwards.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace segue::task::test {

class TempDir {
 public:
   TempDir() {
      std::string pattern =
          (std::filesystem::temp_directory_path() / "segue-task-test-XXXXXX").string();
      if (::mkdtemp(pattern.data()) == nullptr)
         throw std::runtime_error("mkdtemp failed");
      path_ = pattern;
   }
   ~TempDir() {
      std::error_code ec;
      std::filesystem::remove_all(path_, ec);
   }
   TempDir(const TempDir &) = delete;
   TempDir &operator=(const TempDir &) = delete;

   const std::filesystem::path &path() const { return path_; }

   // Writes `contents` to `name` inside the folder and returns the full path.
   std::string write(const std::string &name, const std::string &contents) const {
      const auto    file = path_ / name;
      std::ofstream out(file, std::ios::binary);
      out << contents;
      return file.string();
   }

 private:
   std::filesystem::path path_;
};

inline std::string read_all(const std::string &path) {
   std::ifstream in(path, std::ios::binary);
   return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

} // namespace segue::task::test
