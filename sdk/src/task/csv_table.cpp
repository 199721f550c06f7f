// Numeric CSV tables: reading demonstrations, and the task layer's adapters of segue/files.
#include "segue/task/csv_table.hpp"

#include "segue/files/files.hpp"

#include "segue/task/errors.hpp"
#include "segue/task/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>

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
   const std::string                text = read_input_file(path, "a CSV file");
   CsvTable                         table;
   std::vector<std::vector<double>> values;
   int                              line_number = 0;
   table.file = path;
   // Lines end in \n, \r\n or a lone \r (as old spreadsheet programs write them).
   for (std::size_t start = 0; start < text.size();) {
      std::size_t end = text.find_first_of("\r\n", start);
      if (end == std::string::npos)
         end = text.size();
      std::string_view line(text.data() + start, end - start);
      start = end + (text.compare(end, 2, "\r\n") == 0 ? 2 : 1);
      ++line_number;
      if (line_number == 1 && line.starts_with("\xEF\xBB\xBF"))
         line.remove_prefix(3); // a UTF-8 byte order mark, as spreadsheet programs write it
      if (line.empty())
         continue;
      const auto fields = split(line);
      if (table.columns.empty() && fields.size() == 1)
         for (const char separator : {'\t', ';'})
            if (line.find(separator) != std::string_view::npos)
               throw InputError(
                   fmt::format("{}: line {}: the columns are separated by {}; expected commas "
                               "(comma-separated values)",
                               path, line_number, separator == '\t' ? "tabs" : "semicolons"));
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
         // A leading '+' is a sign, as strtod and spreadsheets read it; from_chars does not.
         const char *first = f.data() + (f.starts_with('+') && f.size() > 1 && f[1] != '-' ? 1 : 0);
         const auto [end, ec] = std::from_chars(first, f.data() + f.size(), row[i]);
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

std::string read_input_file(const std::string &path, std::string_view expected) {
   try {
      return files::read_input(path, expected);
   } catch (const files::FileError &e) {
      throw InputError(e.what());
   }
}

void write_file_atomically(const std::string &path, std::string_view contents) {
   try {
      files::write_file_atomically(path, contents);
   } catch (const files::FileError &e) {
      throw InputError(e.what());
   }
}

} // namespace segue::task
