#include "workflows/selection_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/ident_log.hpp"

namespace t3tune {
namespace {

IdentLog RobotLog(const std::string& robot, std::uint64_t seed, const SelectionStudyOptions& o) {
  DatasetOptions g;
  g.num_experiments = o.num_experiments;
  g.process_noise_variance = o.process_noise_variance;
  g.seed = seed;
  return ParseIdentLog(FormatCsv(GenerateDataset(g, SyntheticRobot(robot))), robot + " seed " + std::to_string(seed));
}

double ReturnedTrain(const IdentifySummary::Stage& s) { return s.kept_start ? s.initial_train_rmse : s.fitted_train_rmse; }
double ReturnedValidation(const IdentifySummary::Stage& s) {
  return s.kept_start ? s.initial_validation_rmse : s.fitted_validation_rmse;
}

}  // namespace

std::string SelectionStudyRow::Format() const {
  char buf[480];
  std::snprintf(buf, sizeof buf,
                "%-10s seed %2llu %5d samples: chosen %-24s | validation %.4f, best %-24s %.4f, ratio %.3f | "
                "fresh vs F_true %.4f, best %-24s %.4f, ratio %.3f",
                robot.c_str(), static_cast<unsigned long long>(seed), num_samples, chosen.c_str(),
                chosen_validation_rmse, best_on_validation.c_str(), best_validation_rmse, ValidationRatio(),
                chosen_fresh_rmse, best.c_str(), best_fresh_rmse, Ratio());
  return buf;
}

SelectionStudyRow RunSelectionStudyOne(const std::string& robot, std::uint64_t seed, const SelectionStudyOptions& o) {
  const SelectionOptions& so = o.selection;
  const IdentData d = PrepareIdentData(RobotLog(robot, seed, o), so.base.inputs, so.base.differentiator, so.base.split);
  const IdentData fresh =
      PrepareIdentData(RobotLog(robot, seed + 1000, o), so.base.inputs, so.base.differentiator, so.base.split);
  const SelectionResult r = SelectModel(d, so);
  SelectionStudyRow row;
  row.robot = robot;
  row.seed = seed;
  row.num_samples = d.NumSamples();
  row.chosen = r.candidates[static_cast<size_t>(r.chosen)].candidate.Name();
  row.chosen_cv_rmse = r.candidates[static_cast<size_t>(r.chosen)].mean_rmse;
  row.best_fresh_rmse = row.best_validation_rmse = HUGE_VAL;
  for (size_t i = 0; i < r.candidates.size(); ++i) {
    if (!r.candidates[i].evaluated) continue;
    IdentifyOptions fit = CandidateOptions(so.base, r.candidates[i].candidate);
    fit.num_threads = so.num_threads;
    IdentifySummary s;
    const double rmse = TruthRmse(FitIdentData(d, fit, &s), fresh);
    ++row.refits;
    if (rmse < row.best_fresh_rmse) {
      row.best_fresh_rmse = rmse;
      row.best = r.candidates[i].candidate.Name();
    }
    if (static_cast<int>(i) == r.chosen) {
      row.chosen_fresh_rmse = rmse;
      row.chosen_validation_rmse = s.validation_rmse;
    }
    if (s.validation_rmse < row.best_validation_rmse) {
      row.best_validation_rmse = s.validation_rmse;
      row.best_on_validation = r.candidates[i].candidate.Name();
    }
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
