#include "t3tune/core/csv_table.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/csv_row.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/quote.hpp"

namespace t3tune {
namespace {

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  size_t start = 0;
  while (true) {
    size_t comma = line.find(',', start);
    cells.push_back(Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

}  // namespace

int CsvTable::FindColumn(const std::string& name) const {
  for (size_t c = 0; c < names.size(); ++c) {
    if (names[c] == name) return static_cast<int>(c);
  }
  return -1;
}

const std::vector<double>& CsvTable::Column(const std::string& name, const std::string& source) const {
  const int c = FindColumn(name);
  if (c < 0) {
    std::string have;
    for (size_t k = 0; k < names.size(); ++k) have += (k ? ", " : "") + names[k];
    throw InputError(source + ": missing column " + QuoteForMessage(name) + " (have: " + EscapeForMessage(have, 200) + ")");
  }
  return columns[static_cast<size_t>(c)];
}

void CsvTable::AddColumn(const std::string& name, std::vector<double> values) {
  names.push_back(name);
  columns.push_back(std::move(values));
}

CsvTable ParseCsv(const std::string& text, const std::string& source) {
  CsvTable t;
  std::istringstream in(text);
  std::string line;
  long lineno = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    std::vector<std::string> cells = SplitCells(trimmed);
    if (!have_header) {
      for (size_t c = 0; c < cells.size(); ++c) {
        if (cells[c].empty()) throw InputError::AtLine(source, lineno, "empty column name in header (column " +
                                                                            std::to_string(c + 1) + ")");
        for (size_t k = 0; k < c; ++k) {
          if (cells[k] == cells[c]) throw InputError::AtLine(source, lineno, "duplicate column " + QuoteForMessage(cells[c]));
        }
        char* end = nullptr;
        std::strtod(cells[c].c_str(), &end);
        if (end != cells[c].c_str() && *end == '\0') {
          throw InputError::AtLine(source, lineno, "expected a header row of column names, got numbers");
        }
        // What FormatCsv could not write back (control bytes, quotes, ...) is refused here too.
        const std::string problem = CsvColumnNameProblem(cells[c]);
        if (!problem.empty()) throw InputError::AtLine(source, lineno, "column name " + QuoteForMessage(cells[c]) + " " + problem);
      }
      t.names = cells;
      t.columns.assign(cells.size(), {});
      have_header = true;
      continue;
    }
    if (cells.size() != t.names.size()) {
      throw InputError::AtLine(source, lineno, "expected " + std::to_string(t.names.size()) + " cells, got " +
                                                   std::to_string(cells.size()));
    }
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::string& cell = cells[c];
      char* end = nullptr;
      errno = 0;
      const double v = cell.empty() ? 0.0 : std::strtod(cell.c_str(), &end);
      if (cell.empty() || end == cell.c_str() || *end != '\0') {
        throw InputError::AtLine(source, lineno, "column " + QuoteForMessage(t.names[c]) + ": " + QuoteForMessage(cell) + " is not a number");
      }
      if (!std::isfinite(v)) {
        throw InputError::AtLine(source, lineno, "column " + QuoteForMessage(t.names[c]) + ": value " + QuoteForMessage(cell) + " is not finite");
      }
      t.columns[c].push_back(v);
    }
    t.line_of_row.push_back(lineno);
  }
  if (!have_header) throw InputError(source + ": empty file (expected a header row)");
  return t;
}

CsvTable ReadCsv(const std::string& path) { return ParseCsv(ReadFileToString(path), path); }

std::string CsvColumnNameProblem(const std::string& name) {
  if (name.empty()) return "is empty";
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == ',') return "contains ',' (the CSV cell separator)";
    if (c == '"') return "contains '\"' (a CSV quote)";
    if (c < 0x20 || c == 0x7f) return "contains a control character or line break";
  }
  if (name.front() == ' ' || name.front() == '\t' || name.back() == ' ' || name.back() == '\t') {
    return "starts or ends with a space";
  }
  if (name.front() == '#') return "starts with '#' (a CSV comment)";
  char* end = nullptr;
  std::strtod(name.c_str(), &end);
  if (end != name.c_str() && *end == '\0') return "is a number";
  return "";
}

std::string FormatCsvRow(const std::vector<std::string>& names) {
  std::string out;
  for (size_t c = 0; c < names.size(); ++c) out += (c ? "," : "") + names[c];
  return out + '\n';
}

std::string FormatCsvRow(const std::vector<double>& values) {
  std::string out;
  for (size_t c = 0; c < values.size(); ++c) {
    if (c) out += ',';
    out += FormatDouble(values[c]);
  }
  return out + '\n';
}

std::string FormatCsv(const CsvTable& table) {
  for (const std::string& name : table.names) {
    const std::string problem = CsvColumnNameProblem(name);
    if (!problem.empty()) throw std::invalid_argument("CSV column name " + QuoteForMessage(name) + " " + problem);
  }
  std::string out = FormatCsvRow(table.names);
  const size_t rows = table.NumRows();
  std::vector<double> row(table.columns.size());
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < table.columns.size(); ++c) row[c] = table.columns[c][r];
    out += FormatCsvRow(row);
  }
  return out;
}

void WriteCsvAtomic(const std::string& path, const CsvTable& table) { WriteFileAtomic(path, FormatCsv(table)); }

}  // namespace t3tune
