// What `t3tune export` and the Python module's export() share: a parameter file (or a preset) turned into
// DIR/NAME_params.json and the generated C, everything generated before anything is written.
//
//   ExportRequest q;  q.params_path = "runs/tune/tuned.json";  q.out_dir = "deploy";  q.name = "robot_ctrl";
//   ExportJob job = RunExportJob(q);        // InputError for bad input; job.written lists the files
#pragma once

#include <string>
#include <vector>

#include "t3tune/deploy/c_code.hpp"
#include "t3tune/deploy/parameter_file.hpp"

namespace t3tune {

struct ExportRequest {
  std::string params_path;  // a parameter file (t3tune-params/1) or tune's tuned.json; or:
  std::string preset;       // "default" or "paper" (exactly one of the two)
  std::string out_dir;
  std::string name = "t3tune_controller";  // a C identifier
  std::string precision = "double";        // "double" or "float"
  bool header_only = false;
};

struct ExportJob {
  ParameterFile parameters;
  CCodeOptions code_options;
  std::string params_out;            // DIR/NAME_params.json
  std::vector<std::string> written;  // every file written, params_out first
};

ExportJob RunExportJob(const ExportRequest& request);

}  // namespace t3tune
