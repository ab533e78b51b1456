// t3tune plot: PNG figures from the CSV/JSON files the other commands write.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/io/model_file.hpp"
#include "workflows/model_plots.hpp"
#include "workflows/run_plots.hpp"

namespace t3tune::app {
namespace {

struct PlotOptions {
  std::vector<std::string> trajectories;  // [LABEL=]PATH
  std::string model, history, table2;
  std::string out_dir = "runs/plots";
};

LabelledTable Load(const std::string& spec, const std::string& default_label) {
  const size_t eq = spec.find('=');
  LabelledTable t;
  t.label = eq == std::string::npos ? default_label : spec.substr(0, eq);
  t.source = eq == std::string::npos ? spec : spec.substr(eq + 1);
  t.table = ReadCsv(t.source);
  return t;
}

void RunPlot(const PlotOptions& o) {
  if (o.trajectories.empty() && o.model.empty() && o.history.empty() && o.table2.empty()) {
    throw InputError("plot: nothing to draw; give --trajectory, --model, --history or --table2");
  }
  CheckOutputDirectory(o.out_dir, "--out");
  std::vector<std::string> written;
  std::vector<LabelledTable> runs;
  for (size_t k = 0; k < o.trajectories.size(); ++k) runs.push_back(Load(o.trajectories[k], "run" + std::to_string(k + 1)));
  const FlsModel model = o.model.empty() ? FlsModel() : ReadModelFile(o.model);
  const LabelledTable history = o.history.empty() ? LabelledTable() : Load(o.history, "history");
  const LabelledTable table2 = o.table2.empty() ? LabelledTable() : Load(o.table2, "table2");
  OutputDirectory out(o.out_dir, "--out");  // every input read: only drawing is left
  const std::string& dir = out.path();
  for (const std::string& p : PlotTrajectories(runs, dir)) written.push_back(p);
  if (!o.model.empty()) {
    PlotModelMembership(model, dir + "/membership.png");
    written.push_back(dir + "/membership.png");
  }
  if (!o.history.empty()) written.push_back(PlotTuningHistory(history, dir));
  if (!o.table2.empty()) written.push_back(PlotTable2(table2, dir));
  out.Commit();
  for (const std::string& p : written) std::printf("%s\n", out.FinalName(p).c_str());
}

}  // namespace

void AddPlotCommand(CLI::App& app) {
  auto opts = std::make_shared<PlotOptions>();
  CLI::App* cmd = app.add_subcommand("plot", "PNG figures (paper Figs. 3-8, tuning history, Table 2) from written files");
  cmd->footer(
      "Examples (each first makes what it plots):\n"
      "  t3tune simulate --out runs/a && t3tune simulate --preset paper --out runs/b\n"
      "  t3tune plot --trajectory default=runs/a/trajectory.csv --trajectory paper=runs/b/trajectory.csv --out figs\n"
      "  t3tune run --out job --evaluations 10 --seeds 2 --no-table --no-plots\n"
      "  t3tune plot --model job/identification/estimator_model.json --history job/tune/history.csv \\\n"
      "      --table2 job/compare/table2.csv --out figs\n"
      "Figures: errors.png, inputs.png, sliding.png, estimate.png, membership.png, tuning_history.png, table2.png");
  cmd->add_option("--trajectory", opts->trajectories, "[LABEL=]trajectory.csv of t3tune simulate (repeatable)");
  cmd->add_option("--model", opts->model, "Model file: MFs and their footprints");
  cmd->add_option("--history", opts->history, "history.csv of t3tune tune");
  cmd->add_option("--table2", opts->table2, "table2.csv of t3tune compare");
  cmd->add_option("--out", opts->out_dir, "Output directory")->capture_default_str();
  cmd->callback([opts] { RunPlot(*opts); });
}

}  // namespace t3tune::app
