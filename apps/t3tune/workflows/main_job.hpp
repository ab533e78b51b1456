// The main job (`t3tune run`, the README's first command): the whole mission on the paper's case study.
//
//   1. identification table: T1, T2, T3 fitted to the committed case-study logs (datasets/, F + d frame) at
//      noise variances 0 / 0.05 / 0.1, validation RMSE against F_true beside the paper's Table 2;
//   2. a robot log: a closed-loop run of the default controller with process noise, logged with measurement
//      noise (what a real robot records), and a T3 model of Delta = F(z) - F(zd) + d identified from it in
//      error coordinates (inputs e1, e3: the controller's estimator);
//   3. tuning: the default spec (tuning/paper.yaml) with the identified model seeding every scenario's
//      estimator, a reduced budget;
//   4. export: the versioned parameter file and the generated C of the tuned controller;
//   5. the case study simulated with the default and the tuned controller, the Table 2 experiment, and plots.
//
//   MainJobOptions o;  o.out_dir = "runs/case-study";
//   MainJobReport r = RunMainJob(o);      // prints progress on stderr; returns what it wrote
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace t3tune {

struct MainJobOptions {
  std::string out_dir = "runs/case-study";
  std::string spec_path;       // empty: <source>/tuning/paper.yaml
  std::string datasets_dir;    // empty: <source>/datasets
  int tune_evaluations = 150;  // the tuner's budget (the spec's own is 400)
  int compare_seeds = 20;
  int threads = 0;             // 0: all cores
  std::uint64_t seed = 1;
  bool identification_table = true;
  bool plots = true;
  bool IsValid(std::string* why) const;
};

struct MainJobReport {
  std::string text;                    // the printed report
  std::vector<std::string> artefacts;  // every file written
  double default_cost = 0.0, tuned_cost = 0.0;
  double default_tracking_rmse = 0.0, tuned_tracking_rmse = 0.0;
  double default_energy = 0.0, tuned_energy = 0.0;
};

MainJobReport RunMainJob(const MainJobOptions& options);

}  // namespace t3tune
