// t3tune eval --model M.json --points P.csv [--out O.csv]
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/io/model_file.hpp"

namespace t3tune::app {
namespace {

struct EvalOptions {
  std::string model_path, points_path, out_path;
};

void RunEval(const EvalOptions& o) {
  if (!o.out_path.empty()) CheckOutputFile(o.out_path, "--out");
  const FlsModel model = ReadModelFile(o.model_path);
  const CsvTable points = ReadCsv(o.points_path);
  std::vector<const std::vector<double>*> cols;
  for (const FlsInput& in : model.inputs) cols.push_back(&points.Column(in.name, o.points_path));
  if (points.FindColumn("y") >= 0) throw InputError(o.points_path + ": has a column 'y', which eval would overwrite");
  FlsEvaluator eval(model);
  std::vector<double> x(model.inputs.size()), y(points.NumRows());
  for (size_t r = 0; r < points.NumRows(); ++r) {
    for (size_t i = 0; i < cols.size(); ++i) x[i] = (*cols[i])[r];
    y[r] = eval.Evaluate(x.data());
  }
  CsvTable out = points;
  out.AddColumn("y", std::move(y));
  if (o.out_path.empty()) {
    std::fputs(FormatCsv(out).c_str(), stdout);
  } else {
    WriteCsvAtomic(o.out_path, out);
  }
  if (eval.workspace().zero_denominators > 0) {
    std::fprintf(stderr, "t3tune eval: %lld of %zu points fell outside every MF support of an input (y = 0 there)\n",
                 static_cast<long long>(eval.workspace().zero_denominators), points.NumRows());
  }
}

}  // namespace

void AddEvalCommand(CLI::App& app) {
  auto opts = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand("eval", "Evaluate an FLS model file at points from a CSV");
  cmd->footer(
      "Example (makes a log and a model first):\n"
      "  t3tune generate-log --out log.csv --seed 1\n"
      "  t3tune identify --data log.csv --out model.json --type t1 --inputs z1,z3 --mfs 3\n"
      "  printf 'z1,z3\\n0.1,0.2\\n-0.5,1.0\\n' > points.csv\n"
      "  t3tune eval --model model.json --points points.csv --out values.csv\n"
      "points.csv has one column per model input, by name; the output repeats them and adds y\n"
      "(docs/formats.md#points-csv).");
  cmd->add_option("--model", opts->model_path, "Model file (JSON, docs/formats.md#model-file)")->required();
  cmd->add_option("--points", opts->points_path, "CSV with one column per model input")->required();
  cmd->add_option("--out", opts->out_path, "Output CSV (default: standard output)");
  cmd->callback([opts] { RunEval(*opts); });
}

}  // namespace t3tune::app
