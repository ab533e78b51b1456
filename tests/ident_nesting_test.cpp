// Nested identification (FitIdentData with IdentifyOptions::nested): T1 from the grid, T2 from the fitted
// T1, T3 from the fitted T2. Asserted on the committed case-study logs and on three synthetic robots of
// other shapes (dataset_generator.hpp: smooth, saturation, product) over 5 data seeds each:
// - the embedding keeps the output: each stage's start has the training RMSE the previous stage returned;
// - training RMSE of the returned models: T3 <= T2 <= T1;
// - every stage returns a model no worse on the validation blocks than its start (its initial guess);
// - the returned model is the stage's fit or its start, whichever the rule picks, re-measured here.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/identify.hpp"

namespace t3tune {
namespace {

double ReturnedTrain(const IdentifySummary::Stage& s) {
  return s.kept_start ? s.initial_train_rmse : s.fitted_train_rmse;
}
double ReturnedValidation(const IdentifySummary::Stage& s) {
  return s.kept_start ? s.initial_validation_rmse : s.fitted_validation_rmse;
}

// Training RMSE of `model` on `d`, computed here with the evaluator (independent of the summary).
double TrainRmse(const FlsModel& model, const IdentData& d) {
  FlsEvaluator eval(model);
  double sum = 0.0;
  int count = 0;
  for (int k = 0; k < d.NumSamples(); ++k) {
    if (d.validation[static_cast<size_t>(k)]) continue;
    const double e = eval.Evaluate(&d.x[static_cast<size_t>(k * d.NumInputs())]) - d.y[static_cast<size_t>(k)];
    sum += e * e;
    ++count;
  }
  return std::sqrt(sum / count);
}

void CheckNesting(const IdentLog& log, IdentifyOptions o, const std::string& what) {
  const IdentData d = PrepareIdentData(log, o.inputs, o.differentiator, o.split, o.frame);
  o.type = FlsType::kT1;
  IdentifySummary s1;
  const FlsModel t1 = FitIdentData(d, o, &s1);
  o.type = FlsType::kT3;
  IdentifySummary s3;
  const FlsModel t3 = FitIdentData(d, o, &s3);
  ASSERT_EQ(s3.stages.size(), 3u) << what;
  // The T3 chain's first stage is the T1 fit (same data, same options: same numbers).
  EXPECT_EQ(ReturnedTrain(s3.stages[0]), s1.train_rmse) << what;
  const double t1_train = TrainRmse(t1, d), t3_train = TrainRmse(t3, d);
  EXPECT_NEAR(t1_train, s1.train_rmse, 1e-12 * t1_train) << what;
  EXPECT_NEAR(t3_train, s3.train_rmse, 1e-12 * t3_train) << what;
  for (size_t k = 0; k < s3.stages.size(); ++k) {
    const IdentifySummary::Stage& st = s3.stages[k];
    if (k > 0) {
      // Embedding T1 in T2 (wl = wu, wlow = wbar) and T2 in T3 (all slices (1, 1)) keeps the output: the
      // same sums in the same order, up to the last bits of the type reduction's weights.
      const double previous = ReturnedTrain(s3.stages[k - 1]);
      EXPECT_NEAR(st.initial_train_rmse, previous, 1e-12 * previous) << what << " stage " << k;
      EXPECT_LE(ReturnedTrain(st), previous * (1.0 + 1e-12)) << what << " stage " << k;
    }
    EXPECT_LE(ReturnedValidation(st), st.initial_validation_rmse) << what << " stage " << k;
  }
  EXPECT_LE(t3_train, t1_train * (1.0 + 1e-12)) << what;
  EXPECT_LE(s3.validation_rmse, s3.initial_validation_rmse) << what;
  std::printf("%-36s train T1 %.4f T2 %.4f T3 %.4f | validation T1 %.4f T3 %.4f (T3 start %.4f)%s%s\n",
              what.c_str(), ReturnedTrain(s3.stages[0]), ReturnedTrain(s3.stages[1]), t3_train,
              ReturnedValidation(s3.stages[0]), s3.validation_rmse, s3.initial_validation_rmse,
              s3.stages[1].kept_start ? " [T2 kept start]" : "", s3.stages[2].kept_start ? " [T3 kept start]" : "");
}

TEST(IdentNesting, CaseStudyLogs) {
  for (const char* name : {"case_study_var0.csv", "case_study_var0.05.csv", "case_study_var0.1.csv"}) {
    const IdentLog log = ReadIdentLog(std::string(T3TUNE_SOURCE_DIR) + "/datasets/" + name);
    CheckNesting(log, CaseStudyIdentifyOptions(FlsType::kT3), name);
  }
}

TEST(IdentNesting, SyntheticRobotsOverFiveSeeds) {
  for (const char* robot : kSyntheticRobots) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      DatasetOptions g;
      g.num_experiments = 16;
      g.measurement_noise_variance = 1e-4;
      g.process_noise_variance = 0.01;
      g.seed = seed;
      const IdentLog log = ParseIdentLog(FormatCsv(GenerateDataset(g, SyntheticRobot(robot))),
                                         std::string(robot) + " seed " + std::to_string(seed));
      IdentifyOptions o;
      o.mfs = {3};
      o.max_iterations = 15;
      CheckNesting(log, o, log.source);
    }
  }
}

}  // namespace
}  // namespace t3tune
