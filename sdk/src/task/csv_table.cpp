#include "segue/task/csv_table.hpp"

#include "segue/task/errors.hpp"
#include "segue/task/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace segue::task {
namespace {

std::vector<std::string_view> split(std::string_view line) {
   std::vector<std::string_view> fields;
   std::size_t                   start = 0;
   while (true) {
      const std::size_t comma = line.find(',', start);
      std::string_view  field = line.substr(start, comma - start);
      while (!field.empty() && (field.front() == ' ' || field.front() == '\t'))
         field.remove_prefix(1);
      while (!field.empty() &&
             (field.back() == ' ' || field.back() == '\t' || field.back() == '\r'))
         field.remove_suffix(1);
      fields.push_back(field);
      if (comma == std::string_view::npos)
         break;
      start = comma + 1;
   }
   return fields;
}

// A field as quoted in an error: control bytes (a UTF-16 file's NULs) as \xNN, and at most 40
// characters, so that a 100 MB field stays one short line.
std::string shown(std::string_view field) {
   std::string out;
   for (const char c : field.substr(0, 40)) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
         out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
      else
         out += c;
   }
   if (field.size() > 40)
      out += fmt::format("... ({} characters)", field.size());
   return out;
}

} // namespace

int CsvTable::column(std::string_view name) const {
   for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name)
         return int(i);
   const std::string hint = closest_match(name, columns);
   throw InputError(
       hint.empty()
           ? fmt::format("{}: column '{}': no such column", file, name)
           : fmt::format("{}: column '{}': no such column (did you mean '{}'?)", file, name, hint));
}

CsvTable read_csv(const std::string &path) {
   std::error_code directory_error;
   if (std::filesystem::is_directory(path, directory_error))
      throw InputError(fmt::format("{}: is a directory, expected a CSV file", path));
   std::ifstream in(path);
   if (!in)
      throw InputError(fmt::format("{}: cannot open the file", path));
   CsvTable table;
   table.file = path;
   std::string                      line;
   std::vector<std::vector<double>> values;
   int                              line_number = 0;
   while (std::getline(in, line)) {
      ++line_number;
      if (line_number == 1 && line.starts_with("\xEF\xBB\xBF"))
         line = line.substr(3); // a UTF-8 byte order mark, as spreadsheet programs write it
      if (line.empty() || line == "\r")
         continue;
      const auto fields = split(line);
      if (table.columns.empty()) {
         for (auto f : fields) {
            if (f.empty())
               throw InputError(fmt::format("{}: line {}: empty column name", path, line_number));
            if (std::find(table.columns.begin(), table.columns.end(), f) != table.columns.end())
               throw InputError(fmt::format("{}: line {}: column '{}' appears twice", path,
                                            line_number, shown(f)));
            table.columns.emplace_back(f);
         }
         continue;
      }
      if (fields.size() != table.columns.size())
         throw InputError(fmt::format("{}: line {}: {} fields, the header has {}", path,
                                      line_number, fields.size(), table.columns.size()));
      std::vector<double> row(fields.size());
      for (std::size_t i = 0; i < fields.size(); ++i) {
         const auto f = fields[i];
         const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), row[i]);
         if (ec != std::errc() || end != f.data() + f.size() || f.empty() || !std::isfinite(row[i]))
            throw InputError(fmt::format("{}: line {}: column '{}': '{}' is not a finite number",
                                         path, line_number, shown(table.columns[i]), shown(f)));
      }
      values.push_back(std::move(row));
      table.lines.push_back(line_number);
   }
   if (table.columns.empty())
      throw InputError(fmt::format("{}: the file is empty", path));
   table.rows.resize(long(values.size()), long(table.columns.size()));
   for (std::size_t r = 0; r < values.size(); ++r)
      for (std::size_t c = 0; c < table.columns.size(); ++c)
         table.rows(long(r), long(c)) = values[r][c];
   return table;
}

void write_file_atomically(const std::string &path, std::string_view contents) {
   const std::string temporary = fmt::format("{}.tmp.{}", path, ::getpid());
   const int         fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
   if (fd < 0)
      throw InputError(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
   std::size_t written = 0;
   while (written < contents.size()) {
      const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
      if (n < 0) {
         if (errno == EINTR)
            continue;
         const int error = errno;
         ::close(fd);
         ::unlink(temporary.c_str());
         throw InputError(fmt::format("{}: cannot write: {}", path, std::strerror(error)));
      }
      written += std::size_t(n);
   }
   const bool synced = ::fsync(fd) == 0;
   const int  sync_error = errno;
   if (::close(fd) != 0 || !synced) {
      const int error = synced ? errno : sync_error;
      ::unlink(temporary.c_str());
      throw InputError(fmt::format("{}: cannot write: {}", path, std::strerror(error)));
   }
   if (std::rename(temporary.c_str(), path.c_str()) != 0) {
      const int error = errno;
      ::unlink(temporary.c_str());
      throw InputError(fmt::format("{}: cannot write: {}", path, std::strerror(error)));
   }
}

} // namespace segue::task
