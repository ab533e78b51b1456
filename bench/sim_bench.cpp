// Closed-loop rollout cost: seconds per rollout for RK4 and CVODE (T = 10 s, Ts = dt = 1e-3, default
// preset with its T3 K = 3 estimator), right-hand-side evaluations per rollout, the ratio
//   rollout time / (evaluations x isolated right-hand-side cost)
// (how much a rollout costs beyond its RHS calls: controller, FLS, integrator bookkeeping), and heap
// allocations per control step, counted by overriding operator new in this program.
// Prints a table; every number is measured in this run. Usage: sim_bench [repeats]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <cstdlib>
#include <new>
#include <vector>

#include "t3tune/control/controller.hpp"
#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/dynamics/expression_plant.hpp"
#include "t3tune/dynamics/model_plant.hpp"
#include "t3tune/dynamics/path_reference.hpp"
#include "t3tune/sim/error_dynamics.hpp"
#include "t3tune/dynamics/reference.hpp"
#include "t3tune/sim/rollout.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace t3tune {
namespace {

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

template <typename F>
double MinTime(int repeats, F f) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto a = std::chrono::steady_clock::now();
    f();
    best = std::min(best, Seconds(a, std::chrono::steady_clock::now()));
  }
  return best;
}

volatile double g_sink = 0.0;

// The RHS alone, on states and times like a rollout's (t advancing by dt / 2, the RK4 stage spacing).
double IsolatedRhsSeconds(int repeats) {
  const UnknownDynamics& plant = *CaseStudyPlant();
  const ErrorDynamics dynamics(plant, *CaseStudyReferencePtr());
  const int n = 2000000;
  const double u[2] = {0.3, -0.1};
  const double t = MinTime(repeats, [&] {
    double x[4] = {0.1, 0.0, 0.2, 1.0}, dx[4];
    double acc = 0.0;
    for (int k = 0; k < n; ++k) {
      dynamics(5e-4 * (k % 20000), x, u, 0.0, dx);
      acc += dx[2];
      x[2] = 0.2 + 1e-9 * dx[2];
    }
    g_sink = acc;
  });
  return t / n;
}

double ControllerStepSeconds(const ControllerConfig& c, int repeats) {
  ControllerState st(c);
  ControllerWorkspace ws(c);
  const UnknownDynamics& plant = *CaseStudyPlant();
  const ErrorDynamics dynamics(plant, *CaseStudyReferencePtr());
  const int n = 200000;
  const double t = MinTime(repeats, [&] {
    st.Reset(c);
    for (int k = 0; k < n; ++k) {
      ControllerInput in;
      in.t = 1e-3 * (k % 10000);
      const double z3d = 1.0;
      in.ref = CaseStudyReferencePtr()->Sample(in.t, &z3d, plant);
      in.z[0] = in.ref.zd[0] + 0.5;
      in.z[1] = in.ref.zd[1] + 0.01;
      in.z[2] = in.ref.zd[2] + 0.3 * std::sin(1e-3 * k);
      g_sink = Step(c, in, &st, &ws).u[0];
    }
  });
  return t / n;
}

}  // namespace
}  // namespace t3tune

int main(int argc, char** argv) {
  using namespace t3tune;
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const ControllerConfig config = MakeControllerConfig(ControllerPreset::kDefault);
  const double rhs = IsolatedRhsSeconds(repeats);
  const double step = ControllerStepSeconds(config, repeats);
  ControllerConfig no_fls = config;
  no_fls.parts.estimator = false;
  const double step_no_fls = ControllerStepSeconds(no_fls, repeats);
  std::printf("sim_bench: default preset, T3 K = 3 estimator (%d rules), case study, T = 10 s, Ts = dt = 1e-3, "
              "min of %d runs\n", config.estimator.layout.num_rules, repeats);
  std::printf("  isolated RHS call            %8.1f ns\n", 1e9 * rhs);
  std::printf("  isolated controller Step     %8.1f ns   (%.1f ns with the estimator off)\n", 1e9 * step,
              1e9 * step_no_fls);
  std::printf("  %-6s %11s %10s %10s %17s %22s %12s %8s\n", "", "s/rollout", "RHS evals", "RHS share",
              "time/(evals*RHS)", "time/(evals*RHS+N*Step)", "allocs/step", "rmse");
  for (Integrator integrator : {Integrator::kRk4, Integrator::kCvode}) {
    Scenario s;
    s.integrator = integrator;
    RolloutWorkspace ws(config);
    RolloutResult r = Simulate(config, s, &ws);  // warm-up: creates the CVODE memory once
    const double t = MinTime(repeats, [&] { r = Simulate(config, s, &ws); });
    const long before = g_allocations.load();
    Simulate(config, s, &ws);
    const long allocations = g_allocations.load() - before;
    const double ideal = static_cast<double>(r.rhs_evaluations) * rhs;
    const double with_steps = ideal + s.NumSteps() * step;
    std::printf("  %-6s %11.5f %10ld %9.1f%% %17.2f %22.2f %12.4f %8.4f\n", IntegratorToString(integrator), t,
                r.rhs_evaluations, 100.0 * ideal / t, t / ideal, t / with_steps,
                static_cast<double>(allocations) / s.NumSteps(), r.metrics.tracking_rmse);
  }
  std::printf("  (N = 10^4 controller Steps cost %.2f ms per rollout at the isolated cost)\n", 1e3 * step * 10000);

  // The plant kinds in the same run (RK4): the case-study F as formulas (muParser) and a T3 model plant of
  // 5 x 5 MFs on (z1, z3) with the case study's F sampled into its consequents. Targets: <= 1.5x and <= 2.5x the
  // built-in plant's rollout; 0 allocations per step (the per-thread clone happens on the first rollout).
  FlsModel model = FlsModel::MakeGrid(FlsType::kT3, {"z1", "z3"}, {{-2.0, 2.0}, {-2.0, 2.0}}, {5, 5});
  for (size_t r = 0; r < model.upper_rules.size(); ++r) {
    model.upper_rules[r] = 0.1 * static_cast<double>(r % 7) - 0.3;
    model.lower_rules[r] = model.upper_rules[r];
  }
  const std::pair<const char*, PlantPtr> plants[] = {
      {"built-in case_study", CaseStudyPlant()},
      {"expression (same F, d)", std::make_shared<ExpressionPlant>("z1 + z2^2 + z3", "sin(0.1*_pi*t)")},
      {"model (T3, 5 x 5 MFs)", std::make_shared<ModelPlant>(model, "bench")}};
  // With the case-study reference F is needed at z and at zd (zd3 is the plant's own response); the workspace
  // records F(zd) on a scenario's first rollout (its reference tape) and the timed rollouts read it, as every
  // rollout of a tuning run after the first does. The "live" rows evaluate F(zd) on every rollout (the first
  // rollout of a scenario). With a path reference (a lane change) F is needed at z only.
  const std::pair<const char*, ReferencePtr> references[] = {
      {"case-study reference", CaseStudyReferencePtr()},
      {"lane-change reference", std::make_shared<LaneChangePath>(1.0, 1.0, 1.0, 5.0, 0.0, 0.0)}};
  for (const auto& [ref_name, reference] : references) {
  std::printf("  plant kinds, %s (RK4):   s/rollout   vs built-in   allocs/step   status\n", ref_name);
  double builtin_time = 0.0;
  for (bool live : {false, true}) {
  if (live && !reference->FollowsPlant()) continue;
  for (const auto& [name, plant] : plants) {
    Scenario s;
    s.plant = plant;
    s.reference = reference;
    RolloutWorkspace ws(config);
    ws.use_reference_tape = !live;
    Simulate(config, s, &ws);  // warm-up: clones the plant for this workspace (and records the tape)
    const double t = MinTime(repeats, [&] { Simulate(config, s, &ws); });
    const long before = g_allocations.load();
    const RolloutResult r = Simulate(config, s, &ws);
    const long allocations = g_allocations.load() - before;  // a diverged run allocates its reason once
    if (builtin_time == 0.0) builtin_time = t;
    const std::string label = std::string(name) + (live ? ", F(zd) live" : "");
    std::printf("  %-34s %10.5f %12.2fx %12.4f   %s\n", label.c_str(), t, t / builtin_time,
                static_cast<double>(allocations) / s.NumSteps(), RolloutStatusToString(r.status));
  }
  }
  }
  return 0;
}
