// Numeric CSV tables with a header row: demonstrations in, trajectories out.
#pragma once

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

namespace segue::task {

struct CsvTable {
   std::string              file;
   std::vector<std::string> columns;
   Eigen::MatrixXd          rows;  // one row per data line
   std::vector<int>         lines; // the file's line number of each row (blank lines are skipped)

   // Index of a column; throws InputError naming the file and the column (with a did-you-mean).
   int column(std::string_view name) const;
};

// Reads a numeric CSV file. Throws InputError ("<file>: line N: ...") on a missing file, an empty
// file, a row with the wrong number of fields, or a field that is not a finite number.
CsvTable read_csv(const std::string &path);

// files::read_input and files::write_file_atomically (segue/files/files.hpp: regular files only,
// bounded inputs, atomic outputs) with their FileError turned into InputError, as the task layer
// reports every bad file.
std::string read_input_file(const std::string &path, std::string_view expected);
void        write_file_atomically(const std::string &path, std::string_view contents);

} // namespace segue::task
