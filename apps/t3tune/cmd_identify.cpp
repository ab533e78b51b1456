// t3tune identify --data LOG.csv --out M.json [--type t1|t2|t3] [--inputs z1,z2,z3] [--mfs N[,N...]]
//                 [--method equation|output] [--derivatives analytic|automatic|numeric] [--threads N]
//                 [--consequents constant|first-order] [--output-reading own-level|inverse-level|cross-weighted]
//                 [--report R.json]
//                 [--select [--select-types t1,t2,t3] [--select-mfs 2,3,4,5] [--select-regularisations ...]
//                  [--select-methods equation,output] [--select-consequents constant,first-order] [--folds 5] [--seed 1] [--max-fits N] [--table T.csv]
//                  [--plot P.png] [--resume]]
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "cli_checks.hpp"
#include "sigint_flag.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/cancel.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/ident/bootstrap_ensemble.hpp"
#include "t3tune/ident/model_selection.hpp"
#include "workflows/figure.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/identify.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/io/model_file.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"
#include "workflows/identify_job.hpp"

namespace t3tune::app {
namespace {

struct IdentifyCommandOptions {
  IdentifyChoices choices;
  std::string data_path, out_path, report_path;
  bool full = false;
  // --select
  bool select = false;
  SelectionChoices selection;
  std::string table_path, plot_path;
  bool resume = false;
  nlohmann::json options_identity;  // the selection's options as given (SelectionOptionsIdentity)
  // --bootstrap N (-1: off)
  BootstrapOptions bootstrap{-1};
};

// Mean cross-validation RMSE against the parameter count, one series per type (and the chosen one).
void PlotCandidates(const std::string& path, const SelectionResult& r) {
  FigurePanel p{"cross-validation RMSE of every candidate (mean over folds)", "parameters", "RMSE vs y", {}};
  p.log_y = true;
  for (FlsType type : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
    FigureSeries s{FlsTypeToString(type), {}, {}};
    s.points = true;
    for (const CandidateResult& c : r.candidates) {
      if (c.evaluated && c.candidate.type == type && std::isfinite(c.mean_rmse)) {
        s.x.push_back(c.num_parameters);
        s.y.push_back(c.mean_rmse);
      }
    }
    if (!s.x.empty()) p.series.push_back(s);
  }
  const CandidateResult& c = r.candidates[static_cast<size_t>(r.chosen)];
  FigureSeries chosen{"chosen: " + c.candidate.Name(), {static_cast<double>(c.num_parameters)}, {c.mean_rmse}};
  chosen.points = true;
  p.series.push_back(chosen);
  WritePngFigure(path, {p});
}

// What a selection's results depend on, as the command line gives it: every option of `identify` but those
// that only say where to write or what to print, the thread count (the same bytes for any) and the log's
// path (the log counts by its contents).
nlohmann::json SelectionOptionsIdentity(const CLI::App& cmd) {
  static const std::set<std::string> ignored = {"--data", "--out",      "--report", "--table", "--plot",
                                                "--threads", "--resume", "--progress", "--full", "--help"};
  nlohmann::json j = nlohmann::json::object();
  for (const CLI::Option* opt : cmd.get_options()) {
    if (opt->get_lnames().empty()) continue;
    const std::string name = "--" + opt->get_lnames().front();
    if (ignored.count(name) != 0) continue;
    j[name] = opt->count() > 0 ? nlohmann::json(opt->results()) : nlohmann::json(opt->get_default_str());
  }
  return j;
}

void RunSelect(const IdentifyCommandOptions& o, const IdentifyOptions& identify, const IdentLog& log) {
  const std::string table = o.table_path.empty() ? o.out_path + ".candidates.csv" : o.table_path;
  const std::string plot = o.plot_path.empty() ? o.out_path + ".candidates.png" : o.plot_path;
  // The finished fits go to OUT.selection-progress.jsonl.partial while the selection runs and land beside the
  // model with the other files; --resume continues a killed run's (or, failing that, a finished run's).
  const std::string progress_path = o.out_path + ".selection-progress.jsonl";
  SelectProgressOptions progress;
  progress.path = progress_path + ".partial";  // OutputFiles' staged name
  progress.finished_path = progress_path;
  progress.resume = o.resume;
  progress.identity = {{"log", ContentChecksum(ReadFileToString(o.data_path))}, {"options", o.options_identity}};
  namespace fs = std::filesystem;
  if (o.resume && !fs::exists(progress.path) && !fs::exists(progress_path)) {
    std::fprintf(stderr, "t3tune identify: --resume: no selection progress at %s: starting the selection from the "
                         "beginning\n", progress_path.c_str());
  }
  SelectJob job;
  try {
    job = RunSelectJob(log, identify, o.selection, o.out_path, table, progress);
  } catch (const Cancelled&) {
    if (fs::exists(progress.path)) {
      std::fprintf(stderr, "t3tune identify: the finished fits are kept in %s; --resume continues from them\n",
                   progress.path.c_str());
    }
    throw;
  }
  if (job.fits_recorded > 0) {
    std::printf("resumed: %ld (group, fold) fits taken from %s\n", job.fits_recorded, progress.path.c_str());
  }
  if (identify.choose_half_window) {
    std::printf("differentiator half-window %g median steps (chosen by GCV)\n", job.half_window);
  }
  const SelectionResult& r = job.result;
  OutputFiles out;  // the model, its table, report, plot and progress appear together or not at all
  WriteModelFile(out.Stage(o.out_path), r.model);
  WriteFileAtomic(out.Stage(table), r.TableCsv());
  const std::string report_path = o.report_path.empty() ? o.out_path + ".report.json" : o.report_path;
  WriteJsonFileAtomic(out.Stage(report_path), job.report);
  const bool plotted = GnuplotAvailable();
  if (plotted) PlotCandidates(out.Stage(plot), r);
  // Staged last (it is written already): a run that fails before this point keeps it for --resume.
  if (out.Stage(progress_path) != progress.path) throw std::logic_error("identify: staged progress path");
  out.Commit();
  std::printf("%s\n", r.BriefReport().c_str());
  std::printf("  model: %s\n  candidates: %s\n  plot: %s\n  report: %s\n  progress: %s\n", o.out_path.c_str(),
              table.c_str(), plotted ? plot.c_str() : "(gnuplot not found: no plot)", report_path.c_str(),
              progress_path.c_str());
}

void RunIdentify(IdentifyCommandOptions o) {
  CheckOutputFile(o.out_path, "--out");
  if (!o.report_path.empty()) CheckOutputFile(o.report_path, "--report");
  IdentifyOptions options = o.choices.Resolve();
  // Ctrl-C: every fit polls the flag; the Cancelled thrown reaches main() before any file is written.
  const SigintFlag interrupted;
  options.cancel = interrupted.get();
  std::string why;
  const bool bootstrap = o.bootstrap.num_models != -1;
  if (bootstrap) {
    o.bootstrap.num_threads = options.num_threads;
    if (!o.bootstrap.IsValid(&why)) throw InputError("--bootstrap: " + why);
    if (o.select) throw InputError("--bootstrap and --select: run the selection first, then bootstrap its choice");
  }
  if (o.resume && !o.select) throw InputError("--resume: only with --select (a single fit has nothing to resume)");
  const IdentLog log = o.choices.ReadLog(o.data_path);
  // One run at a time writes OUT and the files beside it (its progress file above all): taken before any fit.
  const OutputFileLock lock(o.out_path, "--out");
  if (bootstrap) {
    const IdentData data = PrepareIdentData(log, options.inputs, options.differentiator, options.split, options.frame);
    const BootstrapResult r = BootstrapEnsemble(data, options, o.bootstrap);
    WriteBootstrapEnsemble(o.out_path, r);
    std::printf("bootstrap: %d models on resamples of %d blocks (seed %llu); index %s\n", o.bootstrap.num_models,
                r.num_blocks, static_cast<unsigned long long>(r.seed), o.out_path.c_str());
    return;
  }
  if (o.select) {
    RunSelect(o, options, log);
    return;
  }
  IdentifySummary summary;
  const FlsModel model = Identify(log, options, &summary);
  OutputFiles out;  // the model and its report appear together or not at all
  WriteModelFile(out.Stage(o.out_path), model);
  const std::string report_path = o.report_path.empty() ? o.out_path + ".report.json" : o.report_path;
  WriteJsonFileAtomic(out.Stage(report_path), o.choices.Report(summary, o.out_path));
  out.Commit();
  std::printf("%s\n", o.full ? summary.FullReport().c_str() : summary.BriefReport().c_str());
  std::printf("  model: %s\n  report: %s\n", o.out_path.c_str(), report_path.c_str());
}

}  // namespace

void AddIdentifyCommand(CLI::App& app) {
  auto o = std::make_shared<IdentifyCommandOptions>();
  CLI::App* cmd = app.add_subcommand("identify", "Fit a T1/T2/T3 FLS model of F + d to a log (Ceres)");
  cmd->footer(
      "Example (the case-study settings of docs/identification.md, on a log made first):\n"
      "  t3tune generate-log --out log.csv --process-variance 0.1 --seed 3\n"
      "  t3tune identify --data log.csv --out model.json --type t3 \\\n"
      "      --inputs z1,z2,z3,t --mfs 2,5,2,8 --interaction 1e-2 --shape-prior 1e-2 \\\n"
      "      --upper-width 1.0 --lower-width 0.6 --max-iterations 30 --threads 2\n"
      "The log needs columns t,z1,z2,z3,u1,u2 (F_true optional, for reporting; docs/formats.md#log-csv).\n"
      "The target is y = z3' - z2*u1 [m/s]. The model file format is in docs/formats.md#model-file (read by t3tune eval); the report\n"
      "JSON (default M.json.report.json) has the RMSEs, the Ceres summary and the times.");
  cmd->add_option("--data", o->data_path, "Log CSV")->required();
  cmd->add_option("--out", o->out_path, "Model file to write (JSON)")->required();
  cmd->add_option("--report", o->report_path, "Report JSON (default: OUT.report.json)");
  cmd->add_option("--type", o->choices.type, "t1, t2 or t3")->capture_default_str();
  cmd->add_option("--inputs", o->choices.inputs, "Model inputs: log column names (t allowed)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--mfs", o->choices.mfs, "MFs per input: one number, or one per input")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--method", o->choices.method, "equation or output (error)")->capture_default_str();
  cmd->add_option("--consequents", o->choices.consequents,
                  "Rule consequents: constant, or first-order (linear in the inputs, Takagi-Sugeno)")
      ->capture_default_str();
  cmd->add_option("--output-reading", o->choices.output_reading,
                  "T3 output reading of paper (23): own-level, inverse-level or cross-weighted (docs/evaluator.md)")
      ->capture_default_str();
  cmd->add_option("--frame", o->choices.frame,
                  "plant: fit F(z) + d; error: fit F(z) - F(zd) + d from a closed-loop log with e1, e2, e3 columns; "
                  "unicycle: a log in robot coordinates (t, x, y, theta, v, omega), converted through --chart")
      ->capture_default_str();
  cmd->add_option("--chart", o->choices.chart, "With --frame unicycle: the chart, x (|theta| < pi/2) or heading")
      ->capture_default_str();
  cmd->add_option("--wheels", o->choices.wheels,
                  "With --frame unicycle: RADIUS,TRACK [m]; the log has wheel speeds wl, wr [rad/s] instead of v, omega")
      ->delimiter(',');
  cmd->add_option("--loss", o->choices.loss, "Robust loss: none, huber, cauchy, soft_l1")->capture_default_str();
  cmd->add_option("--loss-scale", o->choices.identify.loss_scale, "Robust loss scale (units of y)")
      ->capture_default_str();
  AddThreadsOption(cmd, &o->choices.identify.num_threads, "Threads (Ceres and the variable-projection loop; default 1)");
  cmd->add_option("--derivatives", o->choices.derivatives,
                  "Jacobian: analytic (hand-derived shape gradient), automatic (ceres::Jet) or numeric "
                  "(forward differences); output error uses Jets for analytic and automatic")
      ->capture_default_str();
  cmd->add_flag("--joint", [o](std::int64_t) { o->choices.identify.variable_projection = false; },
                "Solve the joint problem over all parameters (default for equation error without a loss: "
                "consequents projected out)");
  cmd->add_option("--max-iterations", o->choices.identify.max_iterations, "Levenberg-Marquardt iterations")
      ->capture_default_str();
  cmd->add_option("--window", o->choices.identify.window_samples, "Output error: samples per shooting window")
      ->capture_default_str();
  cmd->add_option("--smoothing", o->choices.identify.regularisation.smoothing, "Consequent smoothing weight")
      ->capture_default_str();
  cmd->add_option("--interaction", o->choices.identify.regularisation.interaction,
                  "Consequent interaction weight (pulls towards additive models; use ~1e-2 for trajectory logs)")
      ->capture_default_str();
  cmd->add_option("--shape-prior", o->choices.identify.regularisation.shape,
                  "Weight pulling MF centres/widths to the initial grid (use ~1e-2 for trajectory logs)")
      ->capture_default_str();
  cmd->add_option("--upper-width", o->choices.identify.upper_width_factor, "Initial upper width / centre spacing")
      ->capture_default_str();
  cmd->add_option("--lower-width", o->choices.identify.lower_width_factor,
                  "Initial lower width / centre spacing (T2/T3)")
      ->capture_default_str();
  cmd->add_option("--half-window", o->choices.identify.differentiator.half_window_steps,
                  "Differentiator half-window, in median sampling steps")
      ->capture_default_str();
  cmd->add_flag("--select", o->select,
                "Choose type, MFs, regularisation and method by k-fold cross-validation on time blocks, then "
                "refit the choice on the whole log (--type, --mfs, --method and the regularisation flags are "
                "replaced by the candidates)");
  cmd->add_option("--select-types", o->selection.types, "Selection: FLS types")->delimiter(',')->capture_default_str();
  cmd->add_option("--select-mfs", o->selection.selection.mfs, "Selection: MFs per input")->delimiter(',')->capture_default_str();
  cmd->add_option("--select-regularisations", o->selection.selection.regularisations,
                  "Selection: weights lambda (smoothing = interaction = shape prior = lambda)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--select-methods", o->selection.methods, "Selection: equation, output")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--select-consequents", o->selection.consequents,
                  "Selection: consequent orders, constant and/or first-order (default: --consequents)")
      ->delimiter(',');
  cmd->add_option("--folds", o->selection.selection.folds, "Selection: folds (of whole time blocks)")->capture_default_str();
  cmd->add_option("--seed", o->selection.selection.seed, "Selection: seed of the block shuffle")->capture_default_str();
  cmd->add_option("--max-fits", o->selection.selection.max_fits,
                  "Selection: budget in Levenberg-Marquardt fits (stages x folds; 0: no limit)")
      ->capture_default_str();
  cmd->add_option("--table", o->table_path, "Selection: candidate table CSV (default OUT.candidates.csv)");
  cmd->add_option("--plot", o->plot_path, "Selection: candidate plot PNG (default OUT.candidates.png)");
  cmd->add_flag("--resume", o->resume,
                "Selection: continue a killed selection with the same command: the (group, fold) fits recorded in "
                "OUT.selection-progress.jsonl.partial (or a finished run's OUT.selection-progress.jsonl) are not "
                "run again");
  cmd->add_option("--block", o->choices.identify.split.block_seconds, "Time block length [s] of the split and the folds")
      ->capture_default_str();
  cmd->add_option("--bootstrap", o->bootstrap.num_models,
                  "Identify N models on bootstrap resamples of the log's time blocks; --out is then the ensemble "
                  "index (models written beside it as OUT_STEM.model_NNN.json)");
  cmd->add_option("--bootstrap-seed", o->bootstrap.seed, "Bootstrap: seed of the block draws")->capture_default_str();
  cmd->add_flag("--auto-window", o->choices.identify.choose_half_window,
                "Choose the differentiator half-window from the data (generalised cross-validation of the smoothed "
                "z3 over 3, 4, 6, 8, 12, 16 median steps; replaces --half-window)");
  cmd->add_flag("--full", o->full, "Print Ceres' full report");
  cmd->add_flag("--progress", o->choices.identify.progress, "Print Ceres' iterations");
  cmd->callback([o, cmd] {
    o->options_identity = SelectionOptionsIdentity(*cmd);
    RunIdentify(*o);
  });
}

}  // namespace t3tune::app
