// Identification on the committed case-study logs (datasets/, see datasets/README.md): validation RMSE
// against F_true for T1, T2, T3 at process-noise variances 0, 0.05, 0.1, printed next to the paper's
// Table 2; T3 must be at most the paper's T3 value at each level. And equation vs output error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/identify.hpp"

namespace t3tune {
namespace {

const char* const kLogs[3] = {"case_study_var0.csv", "case_study_var0.05.csv", "case_study_var0.1.csv"};
const double kVariance[3] = {0.0, 0.05, 0.1};
// Paper, Table 2: RMSE of T1, T2, T3 at each noise variance.
const double kPaper[3][3] = {{0.2653, 1.4714, 7.1021}, {0.2570, 1.0421, 3.8156}, {0.1407, 0.3217, 0.5301}};

std::string LogPath(const char* name) { return std::string(T3TUNE_SOURCE_DIR) + "/datasets/" + name; }

IdentifyOptions CaseStudyOptions(FlsType type) { return CaseStudyIdentifyOptions(type); }

TEST(IdentCaseStudy, Table2AgainstThePaper) {
  double rmse[3][3];
  for (int level = 0; level < 3; ++level) {
    const IdentLog log = ReadIdentLog(LogPath(kLogs[level]));
    for (int type = 0; type < 3; ++type) {
      IdentifySummary s;
      Identify(log, CaseStudyOptions(static_cast<FlsType>(type)), &s);
      ASSERT_TRUE(s.has_truth);
      rmse[type][level] = s.validation_truth_rmse;
      // Never worse on the validation blocks than the start of the last stage (the grid guess for T1, the
      // fitted simpler type for T2 and T3): the rule FitIdentData applies against y, the only target a
      // user has. (Against F_true the T3 at variance 0.1 is 6.6 % above its T2 start while better on y.)
      EXPECT_LE(s.validation_rmse, s.initial_validation_rmse) << kLogs[level] << " type " << type;
    }
  }
  std::printf("\nValidation RMSE vs F_true (this toolkit) | paper Table 2\n");
  std::printf("variance      T1       T2       T3   |     T1       T2       T3\n");
  for (int level = 0; level < 3; ++level) {
    std::printf("%-8g %8.4f %8.4f %8.4f  | %8.4f %8.4f %8.4f\n", kVariance[level], rmse[0][level], rmse[1][level],
                rmse[2][level], kPaper[0][level], kPaper[1][level], kPaper[2][level]);
  }
  for (int level = 0; level < 3; ++level) {
    int order[3] = {0, 1, 2};
    std::sort(order, order + 3, [&](int a, int b) { return rmse[a][level] < rmse[b][level]; });
    std::printf("ranking at variance %g: T%d < T%d < T%d\n", kVariance[level], order[0] + 1, order[1] + 1, order[2] + 1);
    EXPECT_LE(rmse[2][level], kPaper[2][level]) << "T3 at variance " << kVariance[level];
  }
}

TEST(IdentCaseStudy, EquationVersusOutputError) {
  // The committed noisiest log: process noise dominates (white, held 1 ms, variance 0.1), the measurement
  // noise is small (variance 1e-4). Equation error treats exactly that noise model; output error wins when
  // the measurement noise dominates. Both facts are asserted, with the numbers printed.
  auto fit = [](const IdentLog& log, IdentMethod method, const std::vector<int>& mfs) {
    IdentifyOptions o = CaseStudyOptions(FlsType::kT3);
    o.method = method;
    o.mfs = mfs;
    IdentifySummary s;
    Identify(log, o, &s);
    return s;
  };
  const IdentLog noisiest = ReadIdentLog(LogPath(kLogs[2]));
  const IdentifySummary ee = fit(noisiest, IdentMethod::kEquationError, {2, 5, 2, 8});
  const IdentifySummary oe = fit(noisiest, IdentMethod::kOutputError, {2, 5, 2, 8});
  std::printf("\n%s: T3 validation RMSE vs F_true: equation %.4f, output %.4f (z3 windows %.4f / %.4f)\n", kLogs[2],
              ee.validation_truth_rmse, oe.validation_truth_rmse, ee.validation_z3_rmse, oe.validation_z3_rmse);
  EXPECT_LT(ee.validation_truth_rmse, oe.validation_truth_rmse);
  EXPECT_LT(oe.validation_truth_rmse, kPaper[2][2]);

  DatasetOptions d;
  d.process_noise_variance = 0.1;
  d.measurement_noise_variance = 1e-3;  // std 0.03 on the logged states
  d.num_experiments = 24;
  d.seed = 5;
  const IdentLog measured = ParseIdentLog(FormatCsv(GenerateDataset(d)), "measurement-noise log");
  const IdentifySummary ee2 = fit(measured, IdentMethod::kEquationError, {2, 4, 2, 6});
  const IdentifySummary oe2 = fit(measured, IdentMethod::kOutputError, {2, 4, 2, 6});
  std::printf("measurement variance 1e-3: equation %.4f, output %.4f\n", ee2.validation_truth_rmse,
              oe2.validation_truth_rmse);
  EXPECT_LT(oe2.validation_truth_rmse, ee2.validation_truth_rmse);
}

}  // namespace
}  // namespace t3tune
