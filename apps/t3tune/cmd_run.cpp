// t3tune run --out DIR: the main job of the README's first command.
// Stage 1 (foundation): build a demo T3 model and evaluate it on a grid. Later stages grow this into
// identify -> tune -> export on the paper's case study.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/io/csv_table.hpp"
#include "t3tune/io/model_file.hpp"

namespace t3tune::app {
namespace {

struct RunOptions {
  std::string out_dir = "runs/case-study";
};

void RunMain(const RunOptions& o) {
  FlsModel model = FlsModel::MakeGrid(FlsType::kT3, {"x1", "x2"}, {{-2.0, 2.0}, {-2.0, 2.0}}, {5, 5});
  const auto target = [](double a, double b) { return std::sin(a) + 0.5 * b * b - 0.3 * a * b; };
  for (int l = 0; l < model.NumRules(); ++l) {
    const double c1 = model.inputs[0].centres[static_cast<size_t>(l / 5)];
    const double c2 = model.inputs[1].centres[static_cast<size_t>(l % 5)];
    model.upper_rules[static_cast<size_t>(l)] = model.lower_rules[static_cast<size_t>(l)] = target(c1, c2);
  }
  const std::string model_path = o.out_dir + "/demo_model.json";
  WriteModelFile(model_path, model);
  FlsEvaluator eval(model);
  CsvTable points;
  std::vector<double> x1, x2, y;
  double sq = 0.0;
  for (int a = 0; a <= 40; ++a) {
    for (int b = 0; b <= 40; ++b) {
      const double x[2] = {-2.0 + 0.1 * a, -2.0 + 0.1 * b};
      x1.push_back(x[0]);
      x2.push_back(x[1]);
      y.push_back(eval.Evaluate(x));
      sq += (y.back() - target(x[0], x[1])) * (y.back() - target(x[0], x[1]));
    }
  }
  points.AddColumn("x1", x1);
  points.AddColumn("x2", x2);
  points.AddColumn("y", y);
  WriteCsvAtomic(o.out_dir + "/demo_values.csv", points);
  std::printf("t3tune run: demo T3 model (2 inputs x 5 MFs, K = 3) written to %s\n", model_path.c_str());
  std::printf("  evaluated on %zu grid points: RMSE vs sin(x1) + 0.5 x2^2 - 0.3 x1 x2 = %.4f\n", y.size(),
              std::sqrt(sq / static_cast<double>(y.size())));
  std::printf("  values: %s/demo_values.csv\n", o.out_dir.c_str());
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "The main job: identify -> tune -> export on the paper's case study");
  cmd->footer("Example:\n  t3tune run --out runs/case-study");
  cmd->add_option("--out", opts->out_dir, "Output directory")->capture_default_str();
  cmd->callback([opts] { RunMain(*opts); });
}

}  // namespace t3tune::app
