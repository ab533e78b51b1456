#include "workflows/selection_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/io/model_file.hpp"

namespace t3tune {
namespace {

IdentLog RobotLog(const std::string& robot, std::uint64_t seed, int experiments, const SelectionStudyOptions& o) {
  DatasetOptions g;
  g.num_experiments = experiments;
  g.process_noise_variance = o.process_noise_variance;
  g.seed = seed;
  return ParseIdentLog(FormatCsv(GenerateDataset(g, SyntheticRobot(robot))), robot + " seed " + std::to_string(seed));
}

double ReturnedTrain(const IdentifySummary::Stage& s) { return s.kept_start ? s.initial_train_rmse : s.fitted_train_rmse; }
double ReturnedValidation(const IdentifySummary::Stage& s) {
  return s.kept_start ? s.initial_validation_rmse : s.fitted_validation_rmse;
}

double RatioOf(const std::vector<double>& rmse, int index) {
  if (index < 0 || rmse.empty()) return std::numeric_limits<double>::quiet_NaN();
  return rmse[static_cast<size_t>(index)] / *std::min_element(rmse.begin(), rmse.end());
}

}  // namespace

double SelectionStudyRow::TargetRatio(int index) const { return RatioOf(fresh_rmse, index < 0 ? chosen : index); }
double SelectionStudyRow::SecondTargetRatio(int index) const { return RatioOf(second_rmse, index < 0 ? chosen : index); }
double SelectionStudyRow::Ratio(int index) const { return RatioOf(truth_rmse, index < 0 ? chosen : index); }
double SelectionStudyRow::SecondRatio(int index) const {
  return RatioOf(second_truth_rmse, index < 0 ? chosen : index);
}

std::string SelectionStudyRow::Format() const {
  const size_t best = static_cast<size_t>(std::min_element(truth_rmse.begin(), truth_rmse.end()) - truth_rmse.begin());
  char buf[480];
  std::snprintf(buf, sizeof buf,
                "%-10s seed %2llu %5d samples: chosen %-24s %.4f | best %-24s %.4f | vs F_true ratio %.3f (second "
                "fresh log %.3f) | vs y ratio %.3f (second %.3f)",
                robot.c_str(), static_cast<unsigned long long>(seed), num_samples,
                table[static_cast<size_t>(chosen)].candidate.Name().c_str(), truth_rmse[static_cast<size_t>(chosen)],
                table[best].candidate.Name().c_str(), truth_rmse[best], Ratio(), SecondRatio(), TargetRatio(),
                SecondTargetRatio());
  return buf;
}

SelectionStudyRow RunSelectionStudyOne(const std::string& robot, std::uint64_t seed, const SelectionStudyOptions& o) {
  const SelectionOptions& so = o.selection;
  auto prepare = [&](const IdentLog& log) {
    return PrepareIdentData(log, so.base.inputs, so.base.differentiator, so.base.split);
  };
  SelectionStudyRow row = ScoreSelection(prepare(RobotLog(robot, seed, o.num_experiments, o)),
                                         prepare(RobotLog(robot, seed + 1000, o.fresh_experiments, o)),
                                         prepare(RobotLog(robot, seed + 2000, o.fresh_experiments, o)), so);
  row.robot = robot;
  row.seed = seed;
  return row;
}

SelectionStudyRow ScoreSelection(const IdentData& d, const IdentData& fresh, const IdentData& second,
                                 const SelectionOptions& so) {
  const SelectionResult r = SelectModel(d, so);
  SelectionStudyRow row;
  row.robot = d.source;
  row.num_samples = d.NumSamples();
  row.table = r.candidates;
  row.chosen = r.chosen;
  for (size_t i = 0; i < r.candidates.size(); ++i) {
    if (!r.candidates[i].evaluated) {  // skipped by a budget: never the best
      for (auto* v : {&row.fresh_rmse, &row.second_rmse, &row.truth_rmse, &row.second_truth_rmse}) v->push_back(HUGE_VAL);
      continue;
    }
    IdentifyOptions fit = CandidateOptions(so.base, r.candidates[i].candidate);
    fit.num_threads = so.num_threads;
    IdentifySummary s;
    const FlsModel m = FitIdentData(d, fit, &s);
    row.fresh_rmse.push_back(TargetRmse(m, fresh));
    row.second_rmse.push_back(TargetRmse(m, second));
    row.truth_rmse.push_back(TruthRmse(m, fresh));
    row.second_truth_rmse.push_back(TruthRmse(m, second));
    if (static_cast<int>(i) == r.chosen) row.chosen_is_final_fit = ModelToJson(m) == ModelToJson(r.model);
    ++row.refits;
    for (size_t k = 0; k < s.stages.size(); ++k) {
      const IdentifySummary::Stage& st = s.stages[k];
      if (k > 0) {
        const double previous = ReturnedTrain(s.stages[k - 1]);
        row.worst_stage_train_increase = std::max(row.worst_stage_train_increase, ReturnedTrain(st) / previous - 1.0);
      }
      if (ReturnedValidation(st) > st.initial_validation_rmse) ++row.stages_worse_than_start;
    }
  }
  return row;
}

std::vector<SelectionStudyRow> RunSelectionStudy(const SelectionStudyOptions& o) {
  std::vector<SelectionStudyRow> rows;
  for (const std::string& robot : o.robots) {
    for (std::uint64_t seed : o.seeds) rows.push_back(RunSelectionStudyOne(robot, seed, o));
  }
  return rows;
}

}  // namespace t3tune
