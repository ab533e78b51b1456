#include "workflows/controller_sensitivity.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>

#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/sim/rollout.hpp"

#ifdef T3TUNE_WITH_OPENMP
#include <omp.h>
#endif

namespace t3tune {
namespace {

struct CellSpec {
  const char* name;
  std::function<void(Scenario*, ControllerConfig*)> change;
};

std::vector<CellSpec> Cells() {
  auto mfs = [](int n) {
    return [n](Scenario*, ControllerConfig* c) {
      c->SetEstimatorModel(FlsModel::MakeGrid(FlsType::kT3, {"e1", "e3"}, {{-2.0, 2.0}, {-2.0, 2.0}}, {n, n}));
    };
  };
  auto ts = [](double v) {
    return [v](Scenario* s, ControllerConfig* c) {
      s->ts = v;
      c->ts = v;
    };
  };
  auto e0 = [](double k) {
    return [k](Scenario* s, ControllerConfig*) {
      for (double& e : s->initial_error) e *= k;
    };
  };
  return {{"base", [](Scenario*, ControllerConfig*) {}},
          {"Ts = 5 ms", ts(5e-3)},
          {"Ts = 10 ms", ts(1e-2)},
          {"e(0) x 0.5", e0(0.5)},
          {"e(0) x 2", e0(2.0)},
          {"plant mild",
           [](Scenario* s, ControllerConfig*) {
             ChainedPlant p;
             p.function = PlantFunction::kMild;
             s->plant = std::make_shared<BuiltinPlant>(p);
           }},
          {"3 x 3 MFs", mfs(3)},
          {"7 x 7 MFs", mfs(7)}};
}

// A standard normal from two raw 64-bit draws (Box-Muller): the same numbers with every standard library.
double Normal(std::mt19937_64* rng) {
  const double u1 = (static_cast<double>((*rng)() >> 11) + 0.5) / 9007199254740992.0;
  const double u2 = static_cast<double>((*rng)() >> 11) / 9007199254740992.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace

ControllerSensitivity RunControllerSensitivity(int seeds, int threads) {
  const std::vector<CellSpec> specs = Cells();
  ControllerSensitivity r;
  r.seeds = seeds;
  r.cells.resize(specs.size());
  const int n_cells = static_cast<int>(specs.size());
  std::vector<double> rmse(static_cast<size_t>(n_cells * seeds * 2)), tv(rmse.size());
  std::vector<int> diverged(rmse.size());
  const int total = n_cells * seeds * 2;
  (void)threads;
#ifdef T3TUNE_WITH_OPENMP
#pragma omp parallel for num_threads(threads > 0 ? threads : omp_get_max_threads()) schedule(dynamic, 1)
#endif
  for (int job = 0; job < total; ++job) {
    const int cell = job / (2 * seeds), seed = (job / 2) % seeds, law = job % 2;
    Scenario s;
    ControllerConfig c = MakeControllerConfig(law == 0 ? ControllerPreset::kDefault : ControllerPreset::kHoldManifold);
    specs[static_cast<size_t>(cell)].change(&s, &c);
    std::mt19937_64 rng(1000 + static_cast<std::uint64_t>(seed));
    for (double& e : s.initial_error) e += 0.1 * Normal(&rng);
    RolloutWorkspace ws(c);
    const RolloutResult res = Simulate(c, s, &ws);
    rmse[static_cast<size_t>(job)] = res.metrics.tracking_rmse;
    tv[static_cast<size_t>(job)] = res.metrics.total_variation;
    diverged[static_cast<size_t>(job)] = res.diverged() ? 1 : 0;
  }
  for (int cell = 0; cell < n_cells; ++cell) {
    SensitivityCell& out = r.cells[static_cast<size_t>(cell)];
    out.name = specs[static_cast<size_t>(cell)].name;
    for (int seed = 0; seed < seeds; ++seed) {
      const size_t j = static_cast<size_t>((cell * seeds + seed) * 2);
      out.default_rmse.push_back(rmse[j]);
      out.hold_rmse.push_back(rmse[j + 1]);
      out.default_tv += tv[j] / seeds;
      out.hold_tv += tv[j + 1] / seeds;
      out.diverged += diverged[j] + diverged[j + 1];
    }
    out.default_mean = MeanWithInterval(out.default_rmse);
    out.hold_mean = MeanWithInterval(out.hold_rmse);
    out.test = WilcoxonSignedRank(out.hold_rmse, out.default_rmse);
  }
  return r;
}

std::string ControllerSensitivity::FormatTable() const {
  std::string s = "| cell | default: tracking RMSE | TV of u | hold_manifold: tracking RMSE | TV of u | p (Wilcoxon) |\n"
                  "|---|---|---|---|---|---|\n";
  char line[256];
  for (const SensitivityCell& c : cells) {
    std::snprintf(line, sizeof line, "| %s | %.4f +- %.4f | %.1f | %.4f +- %.4f | %.1f | %.2g%s |\n", c.name.c_str(),
                  c.default_mean.mean, c.default_mean.half_width, c.default_tv, c.hold_mean.mean,
                  c.hold_mean.half_width, c.hold_tv, c.test.p_value, c.diverged > 0 ? " (diverged runs)" : "");
    s += line;
  }
  return s;
}

}  // namespace t3tune
