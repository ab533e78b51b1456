// history.csv, the tuner's evaluations one row each in history order (initial, start 0's, start 1's, ...):
// evaluation, start (-1 = initial), index_in_start, cost, best_cost (the running minimum), num_diverged, one
// column per variable, one cost column per scenario (cost_<name>). Numbers in shortest round-trip form.
// HistoryCsvWriter writes it row by row while the tuner runs (memory independent of the number of rows);
// TuneHistoryTable (tune_outputs.hpp) builds the same bytes from a finished summary.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "t3tune/tune/evaluation_record.hpp"

namespace t3tune {

std::vector<std::string> HistoryColumnNames(const std::vector<std::string>& variable_names,
                                            const std::vector<std::string>& scenario_names);
// Row `evaluation` of the file; `best_cost` is the lowest cost of rows 0..evaluation.
std::vector<double> HistoryRow(size_t evaluation, const EvaluationRecord& record, double best_cost);

class HistoryCsvWriter {
 public:
  // Creates (or empties) PATH and writes the header. Throws std::invalid_argument for a name history.csv
  // cannot hold (CsvColumnNameProblem), InputError("PATH: ...") when the file cannot be written.
  HistoryCsvWriter(const std::string& path, const std::vector<std::string>& variable_names,
                   const std::vector<std::string>& scenario_names);
  ~HistoryCsvWriter();
  HistoryCsvWriter(const HistoryCsvWriter&) = delete;
  HistoryCsvWriter& operator=(const HistoryCsvWriter&) = delete;

  void Add(const EvaluationRecord& record);  // the next row
  void Finish();                              // flush, sync, close; throws InputError on a write failure
  size_t rows() const { return rows_; }
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void Fail(int err);
  std::string path_;
  std::FILE* file_ = nullptr;
  size_t rows_ = 0;
  double best_ = 0.0;
};

}  // namespace t3tune
