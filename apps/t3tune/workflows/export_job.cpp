#include "workflows/export_job.hpp"

#include <stdexcept>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/deploy/controller_c_generator.hpp"

namespace t3tune {
namespace {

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

}  // namespace

ExportJob RunExportJob(const ExportRequest& o) {
  if (o.params_path.empty() == o.preset.empty()) throw InputError("export: give exactly one of --params and --preset");
  ExportJob job;
  CCodeOptions& code_options = job.code_options;
  code_options.name = o.name;
  std::string why;
  if (!code_options.IsValid(&why)) throw InputError("--name: '" + o.name + "' is not a C identifier " +
                                                    "([A-Za-z_][A-Za-z0-9_]*, at most 40 characters)");
  if (!StringToCPrecision(o.precision, &code_options.precision)) {
    throw InputError("--precision: '" + o.precision + "' is not one of double, float");
  }

  ParameterFile& pf = job.parameters;
  std::string from = o.params_path;
  if (!o.params_path.empty()) {
    pf = ReadParameterOrTunedFile(o.params_path);  // a parameter file, or the tuned.json of `t3tune tune`
  } else {
    ControllerPreset preset;
    if (!StringToControllerPreset(o.preset, &preset)) {
      throw InputError("--preset: '" + o.preset + "' is not one of " + ControllerPresetNames());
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
  job.params_out = o.out_dir + "/" + o.name + "_params.json";
  WriteParameterFile(job.params_out, pf);
  job.written.push_back(job.params_out);
  for (const std::string& f : WriteCCode(o.out_dir, code, o.header_only)) job.written.push_back(f);
  return job;
}

}  // namespace t3tune
