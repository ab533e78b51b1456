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

std::string FormatCsv(const CsvTable& table);
void WriteCsvAtomic(const std::string& path, const CsvTable& table);

}  // namespace t3tune
