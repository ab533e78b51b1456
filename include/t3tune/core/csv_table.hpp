// Numeric CSV tables with a header row: strict reading (every cell a finite number, rows of equal width,
// errors as "FILE:LINE: ...") and full-precision writing (every double round-trips).
//
//   CsvTable t = ReadCsv("log.csv");
//   const std::vector<double>& z1 = t.Column("z1", "log.csv");   // InputError when missing
#pragma once

#include <string>
#include <vector>

namespace t3tune {

struct CsvTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[c][row]
  std::vector<long> line_of_row;             // 1-based file line of each data row, for messages

  size_t NumRows() const { return columns.empty() ? 0 : columns[0].size(); }
  int FindColumn(const std::string& name) const;  // -1 when absent
  // Throws InputError("SOURCE: missing column 'name' (have: t, z1, ...)").
  const std::vector<double>& Column(const std::string& name, const std::string& source) const;
  void AddColumn(const std::string& name, std::vector<double> values);
};

// Reads a CSV file. Blank lines and lines starting with '#' are skipped. Rejects: no header, empty or
// duplicate column names, a row with the wrong number of cells, a cell that is not a number, NaN or inf.
CsvTable ReadCsv(const std::string& path);
CsvTable ParseCsv(const std::string& text, const std::string& source);

// Why `name` cannot be a column name that ParseCsv reads back as written, or "" when it can. This format has no
// quoting, so a name must not contain ',', '"' (other CSV readers would take it as a quote), a line break or
// another control byte, start or end with a space or tab (trimmed on reading), start with '#' (a comment
// line when it is the first column) or be a number.
std::string CsvColumnNameProblem(const std::string& name);

// Throws std::invalid_argument when a column name has a CsvColumnNameProblem (callers check names where the
// user gives them, before any work).
std::string FormatCsv(const CsvTable& table);
void WriteCsvAtomic(const std::string& path, const CsvTable& table);

}  // namespace t3tune
