#include "t3tune/ident/ident_log.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <sstream>
#include <utility>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"

namespace t3tune {
namespace {

long FindHeaderLine(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  long lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    size_t b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    return lineno;
  }
  return 1;
}

std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string HaveList(const CsvTable& t) {
  std::string have;
  for (size_t k = 0; k < t.names.size(); ++k) have += (k ? ", " : "") + t.names[k];
  return have;
}

}  // namespace

bool IdentLogOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (min_rows < 2) return fail("IdentLogOptions::min_rows = " + std::to_string(min_rows) + "; must be >= 2");
  if (!(gap_factor > 1.0)) return fail("IdentLogOptions::gap_factor = " + FormatDouble(gap_factor) + "; must be > 1");
  if (min_segment_rows < 2) {
    return fail("IdentLogOptions::min_segment_rows = " + std::to_string(min_segment_rows) + "; must be >= 2");
  }
  return true;
}

const std::vector<double>& IdentLog::Column(const std::string& name) const {
  const int c = table.FindColumn(name);
  if (c < 0) {
    throw InputError::AtLine(source, header_line, "missing column '" + name + "' (have: " + HaveList(table) + ")");
  }
  return table.columns[static_cast<size_t>(c)];
}

void IdentLog::CheckInputNames(const std::vector<std::string>& names) const {
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == kTruthColumn) {
      throw InputError::AtLine(source, header_line,
                               "model input '" + names[i] + "' is the truth column; it cannot be a model input");
    }
    for (size_t k = 0; k < i; ++k) {
      if (names[k] == names[i]) {
        throw InputError::AtLine(source, header_line, "model input '" + names[i] + "' is listed twice");
      }
    }
    if (!HasColumn(names[i])) {
      throw InputError::AtLine(source, header_line,
                               "model input '" + names[i] + "' is not a column of the log (have: " + HaveList(table) + ")");
    }
  }
}

IdentLog ParseIdentLog(const std::string& text, const std::string& source, const IdentLogOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(source + ": " + why);
  // cells: numbers, finite, equal counts; header: unique names
  return IdentLogFromTable(ParseCsv(text, source), source, FindHeaderLine(text), options);
}

IdentLog IdentLogFromTable(CsvTable table, const std::string& source, long header_line,
                           const IdentLogOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(source + ": " + why);
  IdentLog log;
  log.source = source;
  log.table = std::move(table);
  log.header_line = header_line;
  for (const char* name : kRequiredLogColumns) log.Column(name);

  const size_t n = log.NumRows();
  if (n < static_cast<size_t>(options.min_rows)) {
    const long line = n == 0 ? log.header_line : log.table.line_of_row.back();
    throw InputError::AtLine(source, line,
                             "only " + std::to_string(n) + " data rows; identification needs at least " +
                                 std::to_string(options.min_rows));
  }
  const std::vector<double>& t = log.Time();
  std::vector<double> steps(n - 1);
  for (size_t r = 1; r < n; ++r) {
    if (!(t[r] > t[r - 1])) {
      throw InputError::AtLine(source, log.table.line_of_row[r],
                               "column 't': time " + FormatDouble(t[r]) + " is not greater than " +
                                   FormatDouble(t[r - 1]) + " on line " + std::to_string(log.table.line_of_row[r - 1]) +
                                   "; time must increase strictly");
    }
    steps[r - 1] = t[r] - t[r - 1];
  }
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  log.median_step = sorted[sorted.size() / 2];
  log.min_step = *std::min_element(steps.begin(), steps.end());
  log.max_step = *std::max_element(steps.begin(), steps.end());

  // Segments: split where a step exceeds gap_factor * median.
  int begin = 0;
  auto close = [&](int end) {
    if (end - begin >= options.min_segment_rows) {
      log.segments.push_back({begin, end});
    } else {
      ++log.dropped_segments;
      log.dropped_rows += end - begin;
    }
    begin = end;
  };
  for (size_t r = 1; r < n; ++r) {
    if (steps[r - 1] > options.gap_factor * log.median_step) close(static_cast<int>(r));
  }
  close(static_cast<int>(n));
  if (log.segments.empty()) {
    throw InputError::AtLine(source, log.header_line,
                             "no segment of at least " + std::to_string(options.min_segment_rows) +
                                 " consecutive rows (time steps above " + FormatDouble(options.gap_factor) +
                                 " x the median step " + Short(log.median_step) + " s split the log)");
  }
  return log;
}

IdentLog ReadIdentLog(const std::string& path, const IdentLogOptions& options) {
  return ParseIdentLog(ReadFileToString(path), path, options);
}

}  // namespace t3tune
