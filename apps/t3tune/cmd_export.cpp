// t3tune export --params P.json --out DIR [--name NAME] [--precision double|float] [--header-only]
// Writes DIR/NAME_params.json (the parameter file, re-validated) and the generated C (DIR/NAME.h + DIR/NAME.c,
// or one header-only DIR/NAME.h). docs/deploy.md.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "workflows/export_job.hpp"

namespace t3tune::app {
namespace {

void RunExport(const ExportRequest& o) {
  OutputDirectory out(o.out_dir, "--out");
  ExportRequest staged = o;
  staged.out_dir = out.path();
  const ExportJob job = RunExportJob(staged);
  out.Commit();
  const ControllerConfig& c = job.parameters.controller;
  std::printf("t3tune export: preset %s, estimator %s with %d inputs and %d rules, Ts = %s s, %s precision\n",
              ControllerPresetToString(c.preset), FlsTypeToString(c.estimator.model.type),
              c.estimator.model.NumInputs(), c.estimator.model.NumRules(), FormatDouble(c.ts).c_str(),
              CPrecisionToString(job.code_options.precision));
  std::printf("  wrote %s", out.FinalName(job.params_out).c_str());
  for (size_t k = 1; k < job.written.size(); ++k) std::printf(", %s", out.FinalName(job.written[k]).c_str());
  std::printf("\n  API: %s_init(&state); every Ts: %s_step(&state, t, z, &ref, u, NULL);\n", o.name.c_str(),
              o.name.c_str());
}

}  // namespace

void AddExportCommand(CLI::App& app) {
  auto opts = std::make_shared<ExportRequest>();
  CLI::App* cmd = app.add_subcommand("export", "Export a parameter file and dependency-free C99 for deployment");
  cmd->footer(
      "Examples:\n"
      "  t3tune export --preset default --out deploy --precision float --header-only\n"
      "  t3tune tune --out runs/tune --max-evaluations 10 --quiet\n"
      "  t3tune export --params runs/tune/tuned.json --out deploy --name robot_ctrl\n"
      "--params takes a parameter file (t3tune-params/1) or the tuned.json of `t3tune tune`. Writes\n"
      "DIR/NAME_params.json (what `t3tune simulate --params` runs) and DIR/NAME.h + DIR/NAME.c: C99, no heap, no I/O,\n"
      "only <math.h>; the step agrees with the library's controller to 1e-12 (docs/deploy.md).");
  cmd->add_option("--params", opts->params_path, "Parameter file (t3tune-params/1) or tuned.json");
  cmd->add_option("--preset", opts->preset, "Export a preset instead: default or paper");
  cmd->add_option("--out", opts->out_dir, "Output directory")->required();
  cmd->add_option("--name", opts->name, "C identifier: prefix of the symbols and file names")->capture_default_str();
  cmd->add_option("--precision", opts->precision, "double or float")->capture_default_str();
  cmd->add_flag("--header-only", opts->header_only,
                "One NAME.h; define NAME_IMPLEMENTATION before including it in one translation unit");
  cmd->callback([opts] { RunExport(*opts); });
}

}  // namespace t3tune::app
