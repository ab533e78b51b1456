// The main job end to end on a reduced budget: every artefact exists and parses, and tuning improved the cost.
#include <algorithm>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "t3tune/deploy/parameter_file.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/io/model_file.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

bool IsPng(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  char magic[4] = {};
  f.read(magic, 4);
  return std::string(magic + 1, 3) == "PNG";
}

TEST(MainJob, ReducedRunWritesEveryArtefactAndImprovesTheCost) {
  // One directory per process: two runs of the suite at once (two checkouts, CI beside a developer) never share it.
  const fs::path dir = fs::temp_directory_path() / ("t3tune_main_job_test_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string cmd = std::string(T3TUNE_BINARY) + " run --out " + dir.string() +
                          " --evaluations 25 --seeds 2 > " + (dir.string() + ".stdout") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << dir.string() << ".stdout";

  const CsvTable table = ReadCsv((dir / "identification/table.csv").string());
  EXPECT_EQ(table.NumRows(), 9u);
  const CsvTable log = ReadCsv((dir / "identification/robot_log.csv").string());
  EXPECT_EQ(log.NumRows(), 10001u);
  const FlsModel estimator = ReadModelFile((dir / "identification/estimator_model.json").string());
  EXPECT_EQ(estimator.type, FlsType::kT3);
  EXPECT_EQ(estimator.NumRules(), 25);

  // The plant model the gains are tuned on: the selection's choice on the committed log, and its table.
  const FlsModel plant = ReadModelFile((dir / "identification/plant_model.json").string());
  ASSERT_EQ(plant.inputs.size(), 4u);
  EXPECT_EQ(plant.inputs[3].name, "t");
  const nlohmann::json selection = ReadJsonFile((dir / "identification/plant_selection.json").string());
  EXPECT_EQ(selection.at("candidates").size(), 18u);  // t1, t2, t3 x 2, 3 MFs x 3 regularisations
  EXPECT_TRUE(fs::file_size(dir / "identification/plant_candidates.csv") > 500);

  const nlohmann::json summary = ReadJsonFile((dir / "tune/summary.json").string());
  const double initial = summary.at("initial_cost").get<double>();
  const double best = summary.at("best_cost").get<double>();
  EXPECT_TRUE(std::isfinite(initial));
  EXPECT_LT(best, initial);
  const CsvTable history = ReadCsv((dir / "tune/history.csv").string());
  EXPECT_EQ(history.NumRows(), 26u);  // the initial point + 25
  EXPECT_EQ(ReadJsonFile((dir / "tune/tuned.json").string()).at("format"), "t3tune-tuned/1");

  const ParameterFile pf = ReadParameterFile((dir / "export/t3tune_controller_params.json").string());
  // The exported gains are the guard's pick: one of the tuner's evaluations (the best, unless the guard
  // rejected it), never costlier on the model than the defaults.
  const std::vector<double>& costs = history.Column("cost", "history.csv");
  const double exported = pf.provenance.cost.value();
  EXPECT_TRUE(std::any_of(costs.begin(), costs.end(), [&](double c) { return std::fabs(c - exported) <= 1e-12 * std::fabs(c); }));
  EXPECT_LE(pf.provenance.cost.value(), initial);
  EXPECT_TRUE(fs::file_size(dir / "export/t3tune_controller.c") > 1000);
  EXPECT_TRUE(fs::exists(dir / "export/t3tune_controller.h"));

  for (const char* run : {"default", "tuned"}) {
    const CsvTable traj = ReadCsv((dir / "simulate" / (std::string(run) + "_trajectory.csv")).string());
    EXPECT_EQ(traj.NumRows(), 10001u) << run;
  }
  EXPECT_EQ(ReadCsv((dir / "compare/table2.csv").string()).NumRows(), 30u);  // 3 types x (5 + 5) intensities
  EXPECT_EQ(ReadJsonFile((dir / "compare/table2.json").string()).at("cells").size(), 30u);
  for (const char* png : {"errors", "inputs", "sliding", "estimate", "membership", "tuning_history", "table2"}) {
    EXPECT_TRUE(IsPng(dir / "plots" / (std::string(png) + ".png"))) << png;
  }
  EXPECT_TRUE(fs::file_size(dir / "report.txt") > 500);
  std::ifstream report(dir / "report.txt");
  const std::string text((std::istreambuf_iterator<char>(report)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Validation on the true plant"), std::string::npos);
  EXPECT_NE(text.find("truth cost: default gains"), std::string::npos);
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "left behind: " << e.path();
  }
}

}  // namespace
}  // namespace t3tune
