// t3tune identify --data LOG.csv --out M.json [--type t1|t2|t3] [--inputs z1,z2,z3] [--mfs N[,N...]]
//                 [--method equation|output] [--derivatives analytic|automatic|numeric] [--threads N]
//                 [--report R.json]
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/identify.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/io/model_file.hpp"
#include "workflows/identify_job.hpp"

namespace t3tune::app {
namespace {

struct IdentifyCommandOptions {
  IdentifyChoices choices;
  std::string data_path, out_path, report_path;
  bool full = false;
};

void RunIdentify(const IdentifyCommandOptions& o) {
  const IdentifyOptions options = o.choices.Resolve();
  const IdentLog log = o.choices.ReadLog(o.data_path);
  IdentifySummary summary;
  const FlsModel model = Identify(log, options, &summary);
  WriteModelFile(o.out_path, model);
  const std::string report_path = o.report_path.empty() ? o.out_path + ".report.json" : o.report_path;
  WriteJsonFileAtomic(report_path, o.choices.Report(summary, o.out_path));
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
  cmd->add_option("--threads", o->choices.identify.num_threads, "Threads (Ceres and the variable-projection loop)")
      ->capture_default_str();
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
  cmd->add_flag("--full", o->full, "Print Ceres' full report");
  cmd->add_flag("--progress", o->choices.identify.progress, "Print Ceres' iterations");
  cmd->callback([o] { RunIdentify(*o); });
}

}  // namespace t3tune::app
