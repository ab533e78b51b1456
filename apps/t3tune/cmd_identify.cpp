// t3tune identify --data LOG.csv --out M.json [--type t1|t2|t3] [--inputs z1,z2,z3] [--mfs N[,N...]]
//                 [--method equation|output] [--derivatives analytic|automatic|numeric] [--threads N]
//                 [--report R.json]
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "cli_checks.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/identify.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/io/model_file.hpp"

namespace t3tune::app {
namespace {

struct IdentifyCommandOptions {
  IdentifyOptions identify;
  std::string data_path, out_path, report_path, type = "t3", method = "equation", frame = "plant", loss = "none",
              derivatives = "analytic";
  std::vector<std::string> inputs = {"z1", "z2", "z3"};
  std::vector<int> mfs = {3};
  bool full = false;
};

void RunIdentify(IdentifyCommandOptions o) {
  CheckOutputFile(o.out_path, "--out");
  if (!o.report_path.empty()) CheckOutputFile(o.report_path, "--report");
  if (!StringToFlsType(o.type, &o.identify.type)) throw InputError("--type: expected t1, t2 or t3, got '" + o.type + "'");
  if (!StringToIdentFrame(o.frame, &o.identify.frame)) {
    throw InputError("--frame: expected plant or error, got '" + o.frame + "'");
  }
  if (!StringToIdentMethod(o.method, &o.identify.method)) {
    throw InputError("--method: expected equation or output, got '" + o.method + "'");
  }
  if (!StringToRobustLoss(o.loss, &o.identify.loss)) {
    throw InputError("--loss: expected none, huber, cauchy or soft_l1, got '" + o.loss + "'");
  }
  if (!StringToIdentDerivatives(o.derivatives, &o.identify.derivatives)) {
    throw InputError("--derivatives: expected analytic, automatic or numeric, got '" + o.derivatives + "'");
  }
  o.identify.inputs = o.inputs;
  o.identify.mfs = o.mfs;
  std::string why;
  if (!o.identify.IsValid(&why)) throw InputError("identify: " + why);
  const IdentLog log = ReadIdentLog(o.data_path);
  IdentifySummary summary;
  const FlsModel model = Identify(log, o.identify, &summary);
  WriteModelFile(o.out_path, model);
  const std::string report_path = o.report_path.empty() ? o.out_path + ".report.json" : o.report_path;
  nlohmann::json report = summary.ToJson();
  report["model"] = o.out_path;
  report["options"] = {{"type", o.type}, {"method", o.method}, {"frame", o.frame}, {"loss", o.loss},
                       {"derivatives", o.derivatives},
                       {"loss_scale", o.identify.loss_scale}, {"threads", o.identify.num_threads},
                       {"max_iterations", o.identify.max_iterations}};
  WriteJsonFileAtomic(report_path, report);
  std::printf("%s\n", o.full ? summary.FullReport().c_str() : summary.BriefReport().c_str());
  std::printf("  model: %s\n  report: %s\n", o.out_path.c_str(), report_path.c_str());
}

}  // namespace

void AddIdentifyCommand(CLI::App& app) {
  auto o = std::make_shared<IdentifyCommandOptions>();
  CLI::App* cmd = app.add_subcommand("identify", "Fit a T1/T2/T3 FLS model of F + d to a log (Ceres)");
  cmd->footer(
      "Example (the case-study settings of docs/identification.md):\n"
      "  t3tune identify --data datasets/case_study_var0.1.csv --out model.json --type t3 \\\n"
      "      --inputs z1,z2,z3,t --mfs 2,5,2,8 --interaction 1e-2 --shape-prior 1e-2 \\\n"
      "      --upper-width 1.0 --lower-width 0.6 --max-iterations 30 --threads 2\n"
      "The log needs columns t,z1,z2,z3,u1,u2 (F_true optional, for reporting). The target is\n"
      "y = z3' - z2*u1. The model file is the SPEC section 2 format (read by t3tune eval); the report\n"
      "JSON (default M.json.report.json) has the RMSEs, the Ceres summary and the times.");
  cmd->add_option("--data", o->data_path, "Log CSV")->required();
  cmd->add_option("--out", o->out_path, "Model file to write (JSON)")->required();
  cmd->add_option("--report", o->report_path, "Report JSON (default: OUT.report.json)");
  cmd->add_option("--type", o->type, "t1, t2 or t3")->capture_default_str();
  cmd->add_option("--inputs", o->inputs, "Model inputs: log column names (t allowed)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--mfs", o->mfs, "MFs per input: one number, or one per input")->delimiter(',')->capture_default_str();
  cmd->add_option("--method", o->method, "equation or output (error)")->capture_default_str();
  cmd->add_option("--frame", o->frame,
                  "plant: fit F(z) + d; error: fit F(z) - F(zd) + d from a closed-loop log with e1, e2, e3 columns")
      ->capture_default_str();
  cmd->add_option("--loss", o->loss, "Robust loss: none, huber, cauchy, soft_l1")->capture_default_str();
  cmd->add_option("--loss-scale", o->identify.loss_scale, "Robust loss scale (units of y)")->capture_default_str();
  AddThreadsOption(cmd, &o->identify.num_threads, "Threads (Ceres and the variable-projection loop; default 1)");
  cmd->add_option("--derivatives", o->derivatives,
                  "Jacobian: analytic (hand-derived shape gradient), automatic (ceres::Jet) or numeric "
                  "(forward differences); output error uses Jets for analytic and automatic")
      ->capture_default_str();
  cmd->add_flag("--joint", [o](std::int64_t) { o->identify.variable_projection = false; },
                "Solve the joint problem over all parameters (default for equation error without a loss: "
                "consequents projected out)");
  cmd->add_option("--max-iterations", o->identify.max_iterations, "Levenberg-Marquardt iterations")
      ->capture_default_str();
  cmd->add_option("--window", o->identify.window_samples, "Output error: samples per shooting window")
      ->capture_default_str();
  cmd->add_option("--smoothing", o->identify.regularisation.smoothing, "Consequent smoothing weight")
      ->capture_default_str();
  cmd->add_option("--interaction", o->identify.regularisation.interaction,
                  "Consequent interaction weight (pulls towards additive models; use ~1e-2 for trajectory logs)")
      ->capture_default_str();
  cmd->add_option("--shape-prior", o->identify.regularisation.shape,
                  "Weight pulling MF centres/widths to the initial grid (use ~1e-2 for trajectory logs)")
      ->capture_default_str();
  cmd->add_option("--upper-width", o->identify.upper_width_factor, "Initial upper width / centre spacing")
      ->capture_default_str();
  cmd->add_option("--lower-width", o->identify.lower_width_factor, "Initial lower width / centre spacing (T2/T3)")
      ->capture_default_str();
  cmd->add_option("--half-window", o->identify.differentiator.half_window_steps,
                  "Differentiator half-window, in median sampling steps")
      ->capture_default_str();
  cmd->add_flag("--full", o->full, "Print Ceres' full report");
  cmd->add_flag("--progress", o->identify.progress, "Print Ceres' iterations");
  cmd->callback([o] { RunIdentify(*o); });
}

}  // namespace t3tune::app
