// The dataset generator: the committed logs are exactly what it produces, F_true is the clean truth,
// and both noises have the variances asked for.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/core/atomic_file.hpp"

namespace t3tune {
namespace {

TEST(IdentDataset, CommittedLogsAreReproducible) {
  const char* const names[3] = {"case_study_var0.csv", "case_study_var0.05.csv", "case_study_var0.1.csv"};
  const double variance[3] = {0.0, 0.05, 0.1};
  for (int k = 0; k < 3; ++k) {
    DatasetOptions o;  // the defaults, seed 1: what datasets/README.md documents
    o.process_noise_variance = variance[k];
    const std::string committed = ReadFileToString(std::string(T3TUNE_SOURCE_DIR) + "/datasets/" + names[k]);
    EXPECT_EQ(FormatCsv(GenerateDataset(o)), committed) << names[k];
  }
}

TEST(IdentDataset, StructureAndCleanTruth) {
  DatasetOptions o;
  o.measurement_noise_variance = 0.0;
  const CsvTable table = GenerateDataset(o);
  const IdentLog log = ParseIdentLog(FormatCsv(table), "gen.csv");
  EXPECT_EQ(log.segments.size(), 40u);  // one per experiment, split at the gaps
  EXPECT_EQ(log.dropped_segments, 0);
  EXPECT_GE(log.min_step, 0.008 - 1e-9);
  EXPECT_LE(log.median_step, 0.012 + 1e-9);
  const auto& t = log.Column("t");
  const auto& z1 = log.Column("z1");
  const auto& z2 = log.Column("z2");
  const auto& z3 = log.Column("z3");
  const auto& f = log.Column("F_true");
  // Half a unit in the 7th significant digit: the rounding of each logged value.
  auto half_unit = [](double v) { return v == 0.0 ? 0.0 : 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(v))) - 6); };
  double worst = 0.0, max_abs = 0.0;
  for (size_t r = 0; r < log.NumRows(); ++r) {
    const double truth = z1[r] + z2[r] * z2[r] + z3[r] + std::sin(0.1 * M_PI * t[r]);  // docs/definitions.md#plant-and-reference
    const double rounding = half_unit(f[r]) + half_unit(z1[r]) + 2.0 * std::abs(z2[r]) * half_unit(z2[r]) +
                            half_unit(z3[r]) + 0.1 * M_PI * half_unit(t[r]) + 1e-15;
    worst = std::max(worst, std::abs(f[r] - truth) / rounding);
    max_abs = std::max({max_abs, std::abs(z1[r]), std::abs(z2[r]), std::abs(z3[r])});
  }
  EXPECT_LE(worst, 1.0001);   // F_true agrees with the logged clean state up to the rounding of the log
  EXPECT_LT(max_abs, 5.0);    // the backward-integrated z3(0) keeps the unstable mode bounded
  EXPECT_NE(FormatCsv(table), FormatCsv([] {
              DatasetOptions other;
              other.measurement_noise_variance = 0.0;
              other.seed = 2;
              return GenerateDataset(other);
            }()));
}

// Past t = 1e4 s, 7 significant digits resolve only 10 ms while rows are 8-12 ms apart: the time column gets
// as many digits as the control period needs, so a long log keeps strictly increasing times, each exactly the
// decimal of a whole number of periods.
TEST(IdentDataset, TimesStayStrictlyIncreasingPastTenThousandSeconds) {
  DatasetOptions o;
  o.num_experiments = 3;
  o.gap_seconds = 5e4;  // experiments start at 0, 50000.5 and 100001 s
  const CsvTable table = GenerateDataset(o);
  const std::vector<double>& t = table.Column("t", "gen.csv");
  int would_collide = 0;  // rows whose time rounded to 7 digits equals the previous row's
  auto round7 = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.7g", v);
    return std::strtod(buf, nullptr);
  };
  for (size_t r = 1; r < t.size(); ++r) {
    ASSERT_GT(t[r], t[r - 1]) << "row " << r;
    would_collide += round7(t[r]) == round7(t[r - 1]);
  }
  EXPECT_GT(t.back(), 1e5);
  EXPECT_GT(would_collide, 10);  // what the old rounding did to this log
  for (double v : t) EXPECT_EQ(v, std::round(v * 1000.0) / 1000.0) << v;  // the double nearest k * 1 ms
  // The reader identify uses accepts it (it refuses times that do not increase strictly).
  const IdentLog log = ParseIdentLog(FormatCsv(table), "gen.csv");
  EXPECT_EQ(log.segments.size(), 3u);
}

TEST(IdentDataset, NoiseVariances) {
  // Every noise draw is made whatever the variance, so two logs with one seed differ only by their noise.
  DatasetOptions clean;
  clean.measurement_noise_variance = 0.0;
  DatasetOptions measured = clean;
  measured.measurement_noise_variance = 1e-4;
  DatasetOptions process = clean;
  process.process_noise_variance = 0.1;
  const CsvTable a = GenerateDataset(clean), b = GenerateDataset(measured), c = GenerateDataset(process);
  ASSERT_EQ(a.NumRows(), b.NumRows());
  double sq = 0.0;
  long count = 0;
  for (const char* name : {"z1", "z2"}) {
    const auto& x = a.columns[static_cast<size_t>(a.FindColumn(name))];
    const auto& y = b.columns[static_cast<size_t>(b.FindColumn(name))];
    for (size_t r = 0; r < x.size(); ++r, ++count) sq += (y[r] - x[r]) * (y[r] - x[r]);
  }
  EXPECT_NEAR(sq / count / 1e-4, 1.0, 0.08);  // ~4000 draws: 2.2 % standard error
  // Process noise: the z3 difference grows by Ts * sum of the held w over each sampling interval
  // (variance n * Ts^2 * 0.1 for n control periods; the e^t growth over 10 ms adds ~1 %).
  const auto& t = a.Column("t", "a");
  const auto& z3a = a.Column("z3", "a");
  const auto& z3c = c.Column("z3", "c");
  double ratio_sum = 0.0;
  long intervals = 0;
  for (size_t r = 1; r < t.size(); ++r) {
    const double h = t[r] - t[r - 1];
    if (h > 0.05) continue;  // a gap between experiments
    const double inc = (z3c[r] - z3a[r]) - (z3c[r - 1] - z3a[r - 1]);
    ratio_sum += inc * inc / (0.1 * 1e-3 * h);
    ++intervals;
  }
  EXPECT_NEAR(ratio_sum / intervals, 1.0, 0.1);
}

}  // namespace
}  // namespace t3tune
