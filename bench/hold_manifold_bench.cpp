// A small design experiment for the controller's tracking target (docs/controller.md, "The hold-manifold law"):
// the case study with the given controller settings at measurement noise intensities r in {0, 1e-6, 1e-4}
// unit^2 s (1e-4 is the paper's largest "variance" 0.1 read per sample at Ts = 1 ms), beside the best oracle at
// the same noise. Prints tracking RMSE [0, 10] s, total variation of u and the saturated share.
// Usage: hold_manifold_bench [preset=default] [target=hold_manifold] [normalised=1] [GAIN=VALUE ...] [seeds=N]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "t3tune/control/controller_interface.hpp"
#include "t3tune/sim/rollout.hpp"
#include "workflows/oracle_benchmark.hpp"

int main(int argc, char** argv) {
  using namespace t3tune;
  ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
  int seeds = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const size_t eq = arg.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "argument '%s' is not KEY=VALUE\n", arg.c_str());
      return 2;
    }
    const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
    if (key == "preset") {
      ControllerPreset p;
      if (!StringToControllerPreset(value, &p)) return 2;
      config = MakeControllerConfig(p);
    } else if (key == "target") {
      if (!StringToTrackingTarget(value, &config.tracking_target)) return 2;
    } else if (key == "normalised") {
      config.compensator_normalised = value == "1";
    } else if (key == "compensator") {
      config.parts.compensator = value == "1";
    } else if (key == "zeta") {
      config.compensator_zeta = value == "1";
    } else if (key == "seeds") {
      seeds = std::atoi(value.c_str());
    } else {
      config.gains.Set(key, std::atof(value.c_str()));
    }
  }
  std::printf("| r [unit^2 s] | law: tracking RMSE | TV of u | saturated | oracle: tracking RMSE | TV of u |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (double r : {0.0, 1e-6, 1e-4}) {
    double law_rmse = 0, law_tv = 0, law_sat = 0, or_rmse = 0, or_tv = 0;
    int diverged = 0;
    for (int k = 0; k < seeds; ++k) {
      Scenario s;
      s.measurement_noise_variance = r / s.ts;
      s.measurement_seed = 2 + 7 * static_cast<std::uint64_t>(k);
      FuzzySmcController c(config);
      LoopWorkspace ws;
      const RolloutResult res = Simulate(&c, s, &ws);
      diverged += res.diverged() ? 1 : 0;
      law_rmse += res.metrics.tracking_rmse / seeds;
      law_tv += res.metrics.total_variation / seeds;
      law_sat += res.metrics.saturated_fraction / seeds;
      const OracleResult o = RunOracle(s, BestOracleOptions());
      or_rmse += o.metrics.tracking_rmse / seeds;
      or_tv += o.metrics.total_variation / seeds;
    }
    std::printf("| %g | %.4f%s | %.1f | %.1f %% | %.4f | %.1f |\n", r, law_rmse, diverged ? " (diverged)" : "", law_tv,
                100 * law_sat, or_rmse, or_tv);
  }
  return 0;
}
