// A robot log for identification (docs/formats.md#log-csv): a CSV with a header and at least the columns
// t, z1, z2, z3, u1, u2 (extra columns such as F_true are kept), read with strict validation.
//
//   IdentLog log = ReadIdentLog("robot.csv");          // throws InputError("robot.csv:17: ...")
//   const std::vector<double>& z3 = log.Column("z3");
//   for (const IdentSegment& s : log.segments) { ... rows [s.begin, s.end) ... }
//
// Sampling may be irregular. A time step larger than `gap_factor` times the median step starts a new
// segment (a log may concatenate several experiments); differentiation and output-error windows never
// cross a segment boundary. Every rejection is one line naming the file and the line:
// missing column, non-numeric cell, NaN/inf, wrong cell count, duplicate column, non-increasing time,
// too few rows, a segment layout with no usable segment.
#pragma once

#include <string>
#include <vector>

#include "t3tune/core/csv_table.hpp"

namespace t3tune {

struct IdentLogOptions {
  int min_rows = 20;          // fewer data rows than this is an error
  double gap_factor = 5.0;    // a step > gap_factor * median step splits segments (must be > 1)
  int min_segment_rows = 7;   // shorter segments are dropped (and counted), too short to differentiate
  bool IsValid(std::string* why) const;
};

struct IdentSegment {
  int begin = 0, end = 0;  // data rows [begin, end)
  int NumRows() const { return end - begin; }
};

struct IdentLog {
  std::string source;                 // file name used in messages
  long header_line = 1;               // 1-based line of the header row
  CsvTable table;
  std::vector<IdentSegment> segments;  // usable segments, in time order
  int dropped_segments = 0;            // segments shorter than min_segment_rows
  int dropped_rows = 0;
  double median_step = 0.0;            // seconds
  double min_step = 0.0, max_step = 0.0;

  size_t NumRows() const { return table.NumRows(); }
  bool HasColumn(const std::string& name) const { return table.FindColumn(name) >= 0; }
  // Throws InputError("SOURCE:HEADER_LINE: missing column 'name' (have: ...)").
  const std::vector<double>& Column(const std::string& name) const;
  const std::vector<double>& Time() const { return Column("t"); }
  // Throws InputError at the header line when a name is neither a column nor usable as a model input
  // (F_true is the truth, never an input).
  void CheckInputNames(const std::vector<std::string>& names) const;
};

constexpr const char* kRequiredLogColumns[] = {"t", "z1", "z2", "z3", "u1", "u2"};
constexpr const char* kTruthColumn = "F_true";

IdentLog ReadIdentLog(const std::string& path, const IdentLogOptions& options = IdentLogOptions());
IdentLog ParseIdentLog(const std::string& text, const std::string& source,
                       const IdentLogOptions& options = IdentLogOptions());
// The same checks on a table built in memory (e.g. from arrays): its cells must already be finite, with
// table.line_of_row naming each row in messages and `header_line` the line of the column names.
IdentLog IdentLogFromTable(CsvTable table, const std::string& source, long header_line,
                           const IdentLogOptions& options = IdentLogOptions());

}  // namespace t3tune
