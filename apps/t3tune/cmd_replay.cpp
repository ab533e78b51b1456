// t3tune replay --inputs U.csv [--config C] --out O.csv
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/sim/open_loop.hpp"

namespace t3tune::app {
namespace {

struct ReplayOptions {
  std::string inputs_path, config_path, out_path;
};

void RunReplay(const ReplayOptions& o) {
  CheckOutputFile(o.out_path, "--out");
  const SimConfig config = o.config_path.empty() ? DefaultSimConfig() : ReadSimConfig(o.config_path);
  const Scenario& s = config.scenario;
  if (s.process_noise_variance > 0.0 || s.measurement_noise_variance > 0.0) {
    throw InputError(o.config_path + ": scenario: replay is noise-free; set the noise variances to 0");
  }
  const CsvTable in = ReadCsv(o.inputs_path);
  const std::vector<double>& t = in.Column("t", o.inputs_path);
  const std::vector<double>& u1 = in.Column("u1", o.inputs_path);
  const std::vector<double>& u2 = in.Column("u2", o.inputs_path);
  if (t.empty()) throw InputError(o.inputs_path + ": no data rows");
  for (size_t k = 1; k < t.size(); ++k) {
    if (!(t[k] > t[k - 1])) {
      throw InputError::AtLine(o.inputs_path, in.line_of_row[k], "t must increase (previous row has t = " +
                                                                     std::to_string(t[k - 1]) + ")");
    }
  }
  OpenLoopOptions opt;
  opt.integrator = s.integrator;
  opt.dt = s.dt;
  opt.rtol = s.cvode_rtol;
  opt.atol = s.cvode_atol;
  // z(0): the logged first state when the inputs file has z1, z2, z3 (then the output is compared with the
  // log: "does my model reproduce my log?"), else the scenario's start (its initial_state, or zd(0) + e(0)).
  const bool logged = in.FindColumn("z1") >= 0 && in.FindColumn("z2") >= 0 && in.FindColumn("z3") >= 0;
  double z0[3];
  if (logged) {
    for (int i = 0; i < 3; ++i) z0[i] = in.Column(std::string("z") + char('1' + i), o.inputs_path)[0];
  } else {
    const std::array<double, 3> e0 = s.InitialError();
    double ref_states[kMaxReferenceStates] = {}, zd[3], ud[2];
    s.reference->InitialStates(ref_states);
    s.reference->Kinematics(0.0, ref_states, zd, ud);
    for (int i = 0; i < 3; ++i) z0[i] = zd[i] + e0[i];
  }
  const OpenLoopResult r = SimulateOpenLoop(*s.plant, z0, t, u1, u2, opt);
  CsvTable out;
  std::vector<double> tt(t.begin(), t.begin() + static_cast<long>(r.z.size())), z1, z2, z3;
  for (const auto& z : r.z) {
    z1.push_back(z[0]);
    z2.push_back(z[1]);
    z3.push_back(z[2]);
  }
  out.AddColumn("t", tt);
  out.AddColumn("z1", z1);
  out.AddColumn("z2", z2);
  out.AddColumn("z3", z3);
  if (!r.ok) {
    throw InputError(o.inputs_path + ": the open-loop solution failed (" + r.reason + "); nothing written");
  }
  WriteCsvAtomic(o.out_path, out);
  std::printf("t3tune replay: %zu samples, %s, %ld right-hand-side evaluations; wrote %s\n", r.z.size(),
              IntegratorToString(s.integrator), r.rhs_evaluations, o.out_path.c_str());
  if (logged) {
    std::printf("t3tune replay: RMSE against the logged states:");
    for (int i = 0; i < 3; ++i) {
      const std::vector<double>& z = in.Column(std::string("z") + char('1' + i), o.inputs_path);
      double sum = 0.0;
      for (size_t k = 0; k < r.z.size(); ++k) sum += (r.z[k][i] - z[k]) * (r.z[k][i] - z[k]);
      std::printf(" z%d %.4g", i + 1, std::sqrt(sum / static_cast<double>(r.z.size())));
    }
    std::printf("\n");
  }
}

}  // namespace

void AddReplayCommand(CLI::App& app) {
  auto opts = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand("replay", "Open-loop simulation of logged inputs (zero-order hold)");
  cmd->footer(
      "Example:\n"
      "  printf 't,u1,u2\\n0,1,0\\n0.5,1,0.5\\n1,0,0\\n' > inputs.csv\n"
      "  t3tune replay --inputs inputs.csv --out states.csv\n"
      "inputs.csv has columns t [s], u1 [m/s], u2 [1/s] (increasing t; u held until the next row). Without --config: the\n"
      "case-study plant with d, no noise, z(0) = [1, 0, 1], RK4 with dt = 1e-3. The output has t,z1,z2,z3 at each\n"
      "input time [s, m, 1, m] (docs/formats.md#inputs-csv). When inputs.csv also has z1,z2,z3 (a robot's log),\n"
      "z(0) is its first row and the RMSE against the logged states is printed: with\n"
      "`plant: {kind: model, file: M.json}` in the config this answers whether an identified model reproduces\n"
      "the log.");
  cmd->add_option("--inputs", opts->inputs_path, "CSV with t,u1,u2")->required();
  cmd->add_option("--config", opts->config_path, "Simulation config (YAML): scenario.plant, disturbance, "
                                                 "initial_error / initial_state, integrator, dt, cvode");
  cmd->add_option("--out", opts->out_path, "Output CSV")->required();
  cmd->callback([opts] { RunReplay(*opts); });
}

}  // namespace t3tune::app
