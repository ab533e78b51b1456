// t3tune export --params P.json --out DIR [--name NAME] [--precision double|float] [--header-only]
// Writes DIR/NAME_params.json (the parameter file, re-validated) and the generated C (DIR/NAME.h + DIR/NAME.c,
// or one header-only DIR/NAME.h). SPEC section 8; docs/deploy.md.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/deploy/controller_c_generator.hpp"
#include "t3tune/deploy/parameter_file.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"

namespace t3tune::app {
namespace {

struct ExportOptions {
  std::string params_path, preset, out_dir, name = "t3tune_controller", precision = "double";
  bool header_only = false;
};

// The header comment's account of where the numbers came from.
std::string ProvenanceText(const std::string& from, const ParameterFile& pf) {
  const ParameterProvenance& p = pf.provenance;
  std::string s = "From " + from + ": preset " + ControllerPresetToString(pf.controller.preset) +
                  ", parameters by t3tune " + p.tool_version;
  if (!p.date.empty()) s += " on " + p.date;
  if (!p.spec.empty()) s += "\ntuned with " + p.spec;
  if (p.seed) s += ", seed " + std::to_string(*p.seed);
  if (p.cost) s += ", cost " + FormatDouble(*p.cost);
  if (!p.source.empty()) s += "\nsource: " + p.source;
  return s;
}

void RunExport(const ExportOptions& o) {
  CheckOutputDirectory(o.out_dir, "--out");
  if (o.params_path.empty() == o.preset.empty()) throw InputError("export: give exactly one of --params and --preset");
  CCodeOptions code_options;
  code_options.name = o.name;
  std::string why;
  if (!code_options.IsValid(&why)) throw InputError("--name: '" + o.name + "' is not a C identifier " +
                                                    "([A-Za-z_][A-Za-z0-9_]*, at most 40 characters)");
  if (!StringToCPrecision(o.precision, &code_options.precision)) {
    throw InputError("--precision: '" + o.precision + "' is not one of double, float");
  }

  ParameterFile pf;
  std::string from = o.params_path;
  if (!o.params_path.empty()) {
    pf = ReadParameterOrTunedFile(o.params_path);  // a parameter file, or the tuned.json of `t3tune tune`
  } else {
    ControllerPreset preset;
    if (!StringToControllerPreset(o.preset, &preset)) {
      throw InputError("--preset: '" + o.preset + "' is not one of default, paper");
    }
    pf.controller = MakeControllerConfig(preset);
    pf.provenance.date = UtcTimestamp();
    pf.provenance.source = "t3tune export --preset " + o.preset;
    from = "the " + o.preset + " preset";
  }
  code_options.provenance = ProvenanceText(from, pf);
  CCode code;
  try {
    code = GenerateControllerC(pf.controller, code_options);
  } catch (const std::invalid_argument& e) {  // e.g. a value that does not fit a float
    throw InputError(from + ": cannot generate C: " + e.what());
  }

  // Everything is generated before anything is written; each file is written atomically.
  const std::string params_out = o.out_dir + "/" + o.name + "_params.json";
  WriteParameterFile(params_out, pf);
  const std::vector<std::string> written = WriteCCode(o.out_dir, code, o.header_only);
  const ControllerConfig& c = pf.controller;
  std::printf("t3tune export: preset %s, estimator %s with %d inputs and %d rules, Ts = %s s, %s precision\n",
              ControllerPresetToString(c.preset), FlsTypeToString(c.estimator.model.type),
              c.estimator.model.NumInputs(), c.estimator.model.NumRules(), FormatDouble(c.ts).c_str(),
              CPrecisionToString(code_options.precision));
  std::printf("  wrote %s", params_out.c_str());
  for (const std::string& f : written) std::printf(", %s", f.c_str());
  std::printf("\n  API: %s_init(&state); every Ts: %s_step(&state, t, z, &ref, u, NULL);\n", o.name.c_str(),
              o.name.c_str());
}

}  // namespace

void AddExportCommand(CLI::App& app) {
  auto opts = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export", "Export a parameter file and dependency-free C99 for deployment");
  cmd->footer(
      "Examples:\n  t3tune export --params runs/tune/tuned.json --out deploy --name robot_ctrl\n"
      "  t3tune export --preset default --out deploy --precision float --header-only\n"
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
