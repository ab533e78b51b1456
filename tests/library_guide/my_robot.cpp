// From a log to C code with the t3tune library: identify a T3 model of F + d, close the loop with it as the
// controller's estimator, save the parameter file and generate the C controller.
#include <cstdio>

#include "t3tune/control/controller_config.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/deploy/c_code.hpp"
#include "t3tune/deploy/controller_c_generator.hpp"
#include "t3tune/deploy/parameter_file.hpp"
#include "t3tune/ident/dataset_generator.hpp"
#include "t3tune/ident/identify.hpp"
#include "t3tune/io/model_file.hpp"
#include "t3tune/sim/rollout.hpp"
#include "t3tune/sim/scenario.hpp"

int main() {
  using namespace t3tune;
  // 1. A log (here synthetic; ReadIdentLog("robot.csv") reads yours): t, z1, z2, z3, u1, u2 [, F_true].
  DatasetOptions data;
  data.process_noise_variance = 0.05;
  data.num_experiments = 10;
  const IdentLog log = ParseIdentLog(FormatCsv(GenerateDataset(data)), "generated log");

  // 2. A T3 model of y = z3' - z2 u1 = F(z) + d [m/s] on the inputs z1, z2, z3.
  IdentifyOptions ident;
  ident.inputs = {"z1", "z2", "z3"};
  ident.mfs = {3};
  ident.max_iterations = 20;
  IdentifySummary fit;
  const FlsModel model = Identify(log, ident, &fit);
  WriteModelFile("model.json", model);
  std::printf("validation RMSE against the truth: %.4f m/s\n", fit.validation_truth_rmse);

  // 3. The default controller with that model as its estimator (it estimates F + d: the plant frame).
  ControllerConfig controller = MakeControllerConfig(ControllerPreset::kDefault);
  controller.SetEstimatorModel(model);
  controller.estimator_target = EstimatorTarget::kPlant;
  controller.gains.Set("q0", 20.0);  // InputError if out of range

  // 4. One closed-loop run of the case study (T = 5 s); a diverged run is a status, not an exception.
  Scenario scenario;
  scenario.t_final = 5.0;
  RolloutWorkspace workspace(controller);
  const RolloutResult run = Simulate(controller, scenario, &workspace);
  std::printf("%s: tracking RMSE %.4f m, peak |u| %.3f\n", RolloutStatusToString(run.status),
              run.metrics.tracking_rmse, run.metrics.peak_u);

  // 5. What goes on the robot: the parameter file (read back bit for bit) and the C99 controller.
  ParameterFile params;
  params.controller = controller;
  params.provenance.source = "my_robot example";
  WriteParameterFile("my_robot_params.json", params);
  const ControllerConfig loaded = LoadParameterFile("my_robot_params.json");
  CCodeOptions code;
  code.name = "my_robot";
  for (const std::string& file : WriteCCode("deploy", GenerateControllerC(loaded, code), false)) {
    std::printf("wrote %s\n", file.c_str());
  }
  return run.diverged() || !(loaded.gains == controller.gains) ? 1 : 0;
}
