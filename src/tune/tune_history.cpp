#include "t3tune/tune/tune_history.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "t3tune/core/csv_row.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"

namespace t3tune {

std::vector<std::string> HistoryColumnNames(const std::vector<std::string>& variable_names,
                                            const std::vector<std::string>& scenario_names) {
  std::vector<std::string> names = {"evaluation", "start", "index_in_start", "cost", "best_cost", "num_diverged"};
  names.insert(names.end(), variable_names.begin(), variable_names.end());
  for (const std::string& s : scenario_names) names.push_back("cost_" + s);
  return names;
}

std::vector<double> HistoryRow(size_t evaluation, const EvaluationRecord& r, double best_cost) {
  std::vector<double> row = {static_cast<double>(evaluation), static_cast<double>(r.start),
                             static_cast<double>(r.index_in_start), r.cost, best_cost,
                             static_cast<double>(r.num_diverged)};
  row.insert(row.end(), r.x.begin(), r.x.end());
  row.insert(row.end(), r.scenario_costs.begin(), r.scenario_costs.end());
  return row;
}

HistoryCsvWriter::HistoryCsvWriter(const std::string& path, const std::vector<std::string>& variable_names,
                                   const std::vector<std::string>& scenario_names)
    : path_(path) {
  CsvTable header;  // FormatCsv checks the names and writes the header line
  header.names = HistoryColumnNames(variable_names, scenario_names);
  header.columns.resize(header.names.size());
  const std::string text = FormatCsv(header);
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) throw InputError(path + ": cannot write: " + std::strerror(errno));
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) Fail(errno);
}

HistoryCsvWriter::~HistoryCsvWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void HistoryCsvWriter::Fail(int err) {
  std::fclose(file_);
  file_ = nullptr;
  throw InputError(path_ + ": write failed: " + std::strerror(err));
}

void HistoryCsvWriter::Add(const EvaluationRecord& record) {
  if (file_ == nullptr) throw InputError(path_ + ": write failed earlier");
  best_ = rows_ == 0 ? record.cost : std::min(best_, record.cost);
  const std::string line = FormatCsvRow(HistoryRow(rows_, record, best_));
  // Flushed per row (one small write per evaluation, next to a whole rollout), so the file on disk is the
  // history so far.
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0) Fail(errno);
  ++rows_;
}

void HistoryCsvWriter::Finish() {
  if (file_ == nullptr) return;
  if (std::fflush(file_) != 0 || ::fsync(fileno(file_)) != 0) Fail(errno);
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (closed != 0) throw InputError(path_ + ": write failed: " + std::strerror(errno));
}

}  // namespace t3tune
