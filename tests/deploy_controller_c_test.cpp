// Generated C for the controller step (docs/deploy.md): compiles warning-free as C99 and C++, needs only libm,
// and agrees with the library's Step to 1e-12 — on random inputs from random states (every branch of the law:
// saturation, anti-windup, the boundary layer, b = 0, a <= 0, each composition switch), and over whole
// closed-loop runs of the case study with online adaptation, every step compared, outputs and state.
//
// The generated code is compiled at test time and loaded with dlopen (CompiledCCode), see deploy_fls_c_test.cpp
// for why.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "t3tune/control/controller.hpp"
#include "t3tune/deploy/c_toolchain.hpp"
#include "t3tune/deploy/compiled_c_code.hpp"
#include "t3tune/deploy/controller_c_generator.hpp"
#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/sim/error_dynamics.hpp"
#include "t3tune/sim/noise.hpp"
#include "t3tune/dynamics/reference.hpp"
#include "t3tune/sim/rk4.hpp"
#include "t3tune/sim/rollout.hpp"

namespace t3tune {
namespace {

constexpr double kTol = 1e-12;

// Non-zero initial consequents so the estimator (and its adaptation) matter from the first step.
FlsModel WithConsequents(FlsModel m, std::uint64_t seed, double scale) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  for (size_t l = 0; l < m.upper_rules.size(); ++l) {
    m.upper_rules[l] = u(rng);
    m.lower_rules[l] = m.type == FlsType::kT1 ? m.upper_rules[l] : u(rng);
  }
  return m;
}

struct Variant {
  std::string name;
  ControllerConfig config;
};

// The presets and variants that flip every composition switch and use every controller signal as an input.
std::vector<Variant> Variants() {
  std::vector<Variant> v;
  {
    ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
    c.SetEstimatorModel(WithConsequents(c.estimator.model, 1, 1.0));
    v.push_back({"default", c});
  }
  {
    ControllerConfig c = MakeControllerConfig(ControllerPreset::kPaper);
    c.SetEstimatorModel(WithConsequents(c.estimator.model, 2, 0.5));
    v.push_back({"paper", c});
  }
  {
    ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
    c.sigma_dot_source = SigmaDotSource::kFiltered;
    c.adaptation_signal = AdaptationSignal::kTrackingError;
    c.estimator_target = EstimatorTarget::kPlant;
    c.SetEstimatorModel(WithConsequents(
        FlsModel::MakeGrid(FlsType::kT2, {"z1", "z2", "z3"}, {{-1.0, 1.0}, {-1.0, 2.0}, {-3.0, 3.0}}, {3, 3, 4}), 3, 2.0));
    v.push_back({"filtered_plant_t2", c});
  }
  {
    ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
    c.optimal_inputs = OptimalInputs::kU1;
    c.compensator_channel = CompensatorChannel::kU2;
    c.couple_u1 = true;
    c.compensator_zeta = true;
    c.anti_windup = false;
    c.adaptation_signal = AdaptationSignal::kSlidingVariable;
    c.SetEstimatorModel(WithConsequents(
        FlsModel::MakeGrid(FlsType::kT1, {"e2", "sigma1_dot"}, {{-2.0, 2.0}, {-4.0, 4.0}}, {4, 5}), 4, 1.0));
    v.push_back({"u2_coupled_t1", c});
  }
  {
    ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
    c.parts.feedforward = false;
    c.parts.saturation = false;
    c.parts.optimal = false;
    FlsModel m = FlsModel::MakeGrid(FlsType::kT3, {"sigma1", "e3"}, {{-2.0, 2.0}, {-2.0, 2.0}}, {3, 4});
    m.slices = {{0.3, 0.45}, {0.9, 1.0}};
    c.SetEstimatorModel(WithConsequents(m, 5, 1.0));
    v.push_back({"parts_off_t3_levels", c});
  }
  {
    ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
    c.parts.estimator = false;
    c.parts.compensator = false;
    c.u_max = 3.0;
    v.push_back({"no_estimator", c});
  }
  {
    ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
    c.adaptation_signal = AdaptationSignal::kTrackingError;
    c.SetEstimatorModel(WithConsequents(DefaultEstimatorModel(FlsType::kT1), 8, 0.5));
    v.push_back({"t1_tracking", c});
  }
  {
    // First-order (Takagi-Sugeno) consequents: n + 1 numbers per rule and side, all of them adapted online.
    // The default preset's own estimator structure (T3 on e1, e3) with first-order consequents.
    ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
    c.SetEstimatorModel(WithConsequents(c.estimator.model.WithFirstOrderConsequents(), 9, 0.5));
    v.push_back({"first_order_t3", c});
  }
  {
    ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
    c.adaptation_signal = AdaptationSignal::kTrackingError;
    c.estimator_target = EstimatorTarget::kPlant;
    c.SetEstimatorModel(WithConsequents(
        FlsModel::MakeGrid(FlsType::kT1, {"z1", "z2", "z3"}, {{-1.0, 1.0}, {-1.0, 2.0}, {-3.0, 3.0}}, {2, 3, 2})
            .WithFirstOrderConsequents(),
        10, 0.5));
    v.push_back({"first_order_t1_plant", c});
  }
  {
    // Random gains anywhere inside their bounds (log-uniform where the table says so).
    ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
    std::mt19937_64 rng(6);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (const GainInfo& info : ControllerGainInfo()) {
      c.gains.Set(info.id, info.log_scale ? info.lower * std::pow(info.upper / info.lower, unit(rng))
                                          : info.lower + (info.upper - info.lower) * unit(rng));
    }
    c.SetEstimatorModel(WithConsequents(c.estimator.model, 7, 3.0));
    v.push_back({"random_gains", c});
  }
  {
    ControllerConfig c = MakeControllerConfig(ControllerPreset::kHoldManifold);  // tracking_target hold_manifold
    c.SetEstimatorModel(WithConsequents(c.estimator.model, 11, 1.0));
    v.push_back({"hold_manifold", c});
  }
  {
    // The optional laws together: the hold_manifold preset with the compensator normalised by its input gain
    // (sigma1 = e3 on u1: divided by z2, guarded at uc_gain_guard).
    ControllerConfig c = MakeControllerConfig(ControllerPreset::kHoldManifold);
    c.compensator_normalised = true;
    c.SetEstimatorModel(WithConsequents(c.estimator.model, 9, 1.0));
    v.push_back({"hold_manifold_normalised", c});
  }
  {
    // Both optional laws with the compensator on u2 coupled into u1 (gain c2 + c1 + c3 z2) and the zeta' term,
    // and a hold model whose gradient is 0 (no target) unless u1d moves it.
    ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
    c.tracking_target = TrackingTarget::kHoldManifold;
    c.compensator_normalised = true;
    c.compensator_channel = CompensatorChannel::kU2;
    c.couple_u1 = true;
    c.compensator_zeta = true;
    c.gains.Set("c1", 0.5);
    c.gains.Set("c2", 1.0);
    c.gains.Set("hold_j1", 0.0);
    c.gains.Set("hold_j2", 0.0);
    c.gains.Set("hold_j3", 0.0);
    c.gains.Set("hold_max", 0.3);
    c.SetEstimatorModel(WithConsequents(c.estimator.model, 10, 1.0));
    v.push_back({"hold_u2_normalised_zeta", c});
  }
  return v;
}

bool Close(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::fabs(a - b) <= kTol * std::max(1.0, std::fabs(b));
}

double Diff(double a, double b) { return std::fabs(a - b) / std::max(1.0, std::fabs(b)); }

// Compares every field; returns the largest scaled difference and the name of the first field off by more
// than kTol (empty when none).
double CompareOutputs(const ControllerOutput& c, const ControllerOutput& lib, std::string* bad) {
  double worst = 0.0;
  auto check = [&](const char* name, double a, double b) {
    worst = std::max(worst, std::isnan(b) ? 0.0 : Diff(a, b));
    if (bad->empty() && !Close(a, b)) *bad = name;
  };
  for (int i = 0; i < 2; ++i) {
    check("u", c.u[i], lib.u[i]);
    check("u_ff", c.u_ff[i], lib.u_ff[i]);
    check("u_op", c.u_op[i], lib.u_op[i]);
    check("u_c", c.u_c[i], lib.u_c[i]);
  }
  for (int i = 0; i < 3; ++i) check("e", c.e[i], lib.e[i]);
  for (int i = 0; i < 3; ++i) check("e_target", c.e_target[i], lib.e_target[i]);
  check("uc_gain", c.uc_gain, lib.uc_gain);
  check("fhat", c.fhat, lib.fhat);
  check("sigma1", c.sigma1, lib.sigma1);
  check("sigma1_dot", c.sigma1_dot, lib.sigma1_dot);
  check("kappa", c.kappa, lib.kappa);
  if (bad->empty() && c.saturated != lib.saturated) *bad = "saturated";
  return worst;
}

double CompareStates(const ControllerState& c, const ControllerState& lib, std::string* bad) {
  double worst = 0.0;
  auto check = [&](const std::string& name, double a, double b) {
    worst = std::max(worst, Diff(a, b));
    if (bad->empty() && !Close(a, b)) *bad = "state." + name;
  };
  check("uc", c.uc, lib.uc);
  check("sigma1_prev", c.sigma1_prev, lib.sigma1_prev);
  check("sigma1_dot", c.sigma1_dot, lib.sigma1_dot);
  check("zeta_prev", c.zeta_prev, lib.zeta_prev);
  check("e3_hat", c.e3_hat, lib.e3_hat);
  check("hold_offset", c.hold_offset, lib.hold_offset);
  check("u_prev[0]", c.u_prev[0], lib.u_prev[0]);
  check("u_prev[1]", c.u_prev[1], lib.u_prev[1]);
  if (bad->empty() && c.started != lib.started) *bad = "state.started";
  for (size_t l = 0; l < lib.wbar.size(); ++l) {
    check("wbar[" + std::to_string(l) + "]", c.wbar[l], lib.wbar[l]);
    check("wlow[" + std::to_string(l) + "]", c.wlow[l], lib.wlow[l]);
  }
  return worst;
}

// Random inputs and states that reach every branch: errors from exactly 0 through tiny (inside the sgn
// boundary layer) to large (saturation), inputs held from the last step in and beyond the limits.
class RandomCase {
 public:
  explicit RandomCase(std::uint64_t seed) : rng_(seed) {}

  double Magnitude() {
    const double r = unit_(rng_);
    if (r < 0.05) return 0.0;
    if (r < 0.25) return 1e-3 * Sym();
    if (r < 0.85) return 2.0 * Sym();
    return 8.0 * Sym();
  }
  double Sym() { return 2.0 * unit_(rng_) - 1.0; }

  ControllerInput Input() {
    ControllerInput in;
    in.t = 10.0 * unit_(rng_);
    for (int i = 0; i < 3; ++i) {
      in.ref.zd[i] = 3.0 * Sym();
      in.ref.zd_dot[i] = 2.0 * Sym();
    }
    if (unit_(rng_) < 0.1) in.ref.zd[2] = 7000.0 * unit_(rng_);  // z3d grows like e^t in the case study
    for (int i = 0; i < 3; ++i) in.z[i] = in.ref.zd[i] + Magnitude();
    for (int i = 0; i < 2; ++i) {
      in.ref.ud[i] = unit_(rng_);
      in.ref.ud_dot[i] = -5.0 * in.ref.ud[i];
    }
    return in;
  }

  ControllerState State(const ControllerConfig& config) {
    ControllerState s(config);
    s.uc = 6.0 * Sym();
    s.sigma1_prev = Magnitude();
    s.sigma1_dot = Magnitude();
    s.zeta_prev = Magnitude();
    s.e3_hat = Magnitude();
    s.hold_offset = Magnitude();
    s.u_prev[0] = 12.0 * Sym();
    s.u_prev[1] = 12.0 * Sym();
    s.started = unit_(rng_) < 0.8;
    const double wmax = config.gains[GainId::kWMax];
    for (size_t l = 0; l < s.wbar.size(); ++l) {
      s.wbar[l] = std::min(wmax, 3.0) * Sym();
      s.wlow[l] = config.estimator.model.type == FlsType::kT1 ? s.wbar[l] : std::min(wmax, 3.0) * Sym();
    }
    return s;
  }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
};

const std::set<std::string> kAllowedSymbols = {"sqrt", "exp", "log", "pow", "fabs", "memcpy", "memset", "memmove",
                                               "_GLOBAL_OFFSET_TABLE_"};

struct Compiled {
  CCode code;
  std::unique_ptr<CompiledCCode> lib;
};

Compiled Build(const ControllerConfig& config, const std::string& name) {
  CCodeOptions options;
  options.name = name;
  Compiled c;
  c.code = GenerateControllerC(config, options);
  c.lib = std::make_unique<CompiledCCode>(c.code);  // cc -std=c99 -pedantic -Wall -Wextra -Werror -O2
  return c;
}

// Each variant is generated and compiled once for the whole suite (a compile takes about a second).
Compiled& CompiledVariant(const Variant& v) {
  static std::map<std::string, Compiled> cache;
  auto it = cache.find(v.name);
  if (it == cache.end()) it = cache.emplace(v.name, Build(v.config, "ctrl_" + v.name)).first;
  return it->second;
}

const Variant& FindVariant(const std::string& name) {
  static const std::vector<Variant> variants = Variants();
  for (const Variant& v : variants) {
    if (v.name == name) return v;
  }
  throw std::invalid_argument(name);
}

TEST(DeployControllerC, EveryVariantCompilesStrictlyAsCAndCxxAndNeedsOnlyLibm) {
  for (const Variant& v : Variants()) {
    SCOPED_TRACE(v.name);
    const Compiled& c = CompiledVariant(v);
    for (const std::string& s : UndefinedSymbols(CToolchain(), c.lib->object_path())) {
      EXPECT_EQ(kAllowedSymbols.count(s), 1u) << "needs " << s;
    }
    ScratchDirectory dir("t3tune-ctrl-cxx");
    WriteCCode(dir.path(), c.code, false);
    CToolchain cxx;
    cxx.cc = "c++";
    EXPECT_NO_THROW(CompileCObject(cxx, dir.path() + "/" + c.code.SourceFileName(), dir.path() + "/cxx.o",
                                   {"-x", "c++", "-std=c++11", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O2"}));
  }
}

TEST(DeployControllerC, StepMatchesTheLibraryOnRandomInputsAndStates) {
  for (const Variant& v : Variants()) {
    SCOPED_TRACE(v.name);
    const Compiled& c = CompiledVariant(v);
    ControllerWorkspace ws(v.config);
    RandomCase rnd(100 + v.name.size());
    // The brief's 100 000 for the default composition, 20 000 for each other variant.
    const int n = v.name == "default" ? 100000 : 20000;
    double worst_out = 0.0, worst_state = 0.0;
    int failures = 0;
    long saturated = 0;
    for (int k = 0; k < n && failures < 5; ++k) {
      ControllerState lib_state = rnd.State(v.config);
      const ControllerInput in = rnd.Input();
      c.lib->SetState(lib_state);
      const ControllerOutput lib_out = Step(v.config, in, &lib_state, &ws);
      const ControllerOutput c_out = c.lib->Step(in);
      std::string bad;
      worst_out = std::max(worst_out, CompareOutputs(c_out, lib_out, &bad));
      worst_state = std::max(worst_state, CompareStates(c.lib->GetState(), lib_state, &bad));
      saturated += lib_out.saturated;
      if (!bad.empty()) {
        ++failures;
        ADD_FAILURE() << "sample " << k << ": " << bad << " differs";
      }
    }
    if (v.config.parts.saturation) {
      EXPECT_GT(saturated, n / 20);  // the clipping branches were exercised
    }
    std::printf("[ parity  ] %-20s %6d random steps: max diff outputs %.3g, state %.3g\n", v.name.c_str(), n,
                worst_out, worst_state);
  }
}

// One closed loop on the case-study plant, controller supplied by the caller; noise as the simulator draws
// it (measurement noise on every state at each sample, process noise held over the period).
struct LoopOptions {
  double t_final = 10.0;
  double measurement_variance = 0.0, process_variance = 0.0;
};

// Returns the number of samples run: like the simulator, the loop ends at the first sample whose state is not
// finite or above the divergence bound, or whose controller output is not finite (the paper preset diverges).
int RunLoop(const ControllerConfig& config, const LoopOptions& o,
            const std::function<ControllerOutput(const ControllerInput&, const double* e)>& controller) {
  const UnknownDynamics& plant = *CaseStudyPlant();
  const ErrorDynamics dynamics(plant, *CaseStudyReferencePtr());
  GaussianNoise measurement(2, o.measurement_variance), process(1, o.process_variance);
  double x[kCaseStudyLoopSize] = {1.0, 0.0, 1.0, 0.0};
  const int n = static_cast<int>(std::lround(o.t_final / config.ts));
  for (int k = 0; k <= n; ++k) {
    const double t = k * config.ts;
    const double norm_e = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (!std::isfinite(norm_e) || !std::isfinite(x[3]) || norm_e > 1e4) return k;
    ControllerInput in;
    in.t = t;
    in.ref = CaseStudyReferencePtr()->Sample(t, &x[3], plant);
    for (int i = 0; i < 3; ++i) in.z[i] = in.ref.zd[i] + x[i] + measurement.Next();
    const ControllerOutput out = controller(in, x);
    if (!std::isfinite(out.u[0]) || !std::isfinite(out.u[1]) || !std::isfinite(out.fhat)) return k + 1;
    const double w = process.Next();
    auto rhs = [&](double tt, const double* xx, double* dx) { dynamics(tt, xx, out.u, w, dx); };
    Rk4Step<kCaseStudyLoopSize>(rhs, t, config.ts, x);
  }
  return n + 1;
}

TEST(DeployControllerC, ClosedLoopRunsOfTheCaseStudyAgreeAtEveryStep) {
  // Lockstep: the library's controller drives the plant; the generated one sees the same measurements and must
  // give the same outputs and the same state (adapted consequents included) at every step of the whole run.
  for (const std::string name : {"default", "filtered_plant_t2", "t1_tracking", "first_order_t3", "first_order_t1_plant"}) {
    for (const double noise : {0.0, 0.01}) {
      const Variant& v = FindVariant(name);
      SCOPED_TRACE(v.name + (noise > 0.0 ? " noisy" : " clean"));
      Compiled& c = CompiledVariant(v);
      ControllerState state(v.config);
      ControllerWorkspace ws(v.config);
      c.lib->Init();
      std::string d;
      EXPECT_EQ(CompareStates(c.lib->GetState(), state, &d), 0.0) << d;  // NAME_init == ControllerState(config)
      double worst_out = 0.0, worst_state = 0.0, adapted = 0.0;
      int failures = 0;
      LoopOptions o;
      o.measurement_variance = o.process_variance = noise;
      const int steps = RunLoop(v.config, o, [&](const ControllerInput& in, const double*) {
        const ControllerOutput lib = Step(v.config, in, &state, &ws);
        const ControllerOutput gen = c.lib->Step(in);
        std::string bad;
        worst_out = std::max(worst_out, CompareOutputs(gen, lib, &bad));
        worst_state = std::max(worst_state, CompareStates(c.lib->GetState(), state, &bad));
        if (!bad.empty() && failures++ < 5) {
          ADD_FAILURE() << "t = " << in.t << ": " << bad << " differs";
        }
        return lib;
      });
      EXPECT_EQ(steps, 10001);  // the whole 10 s run (none of these diverges)
      for (size_t l = 0; l < state.wbar.size(); ++l) {
        adapted = std::max(adapted, std::fabs(state.wbar[l] - v.config.estimator.flat.upper_rules[l]));
      }
      EXPECT_GT(adapted, 1e-2);  // online adaptation really moved the consequents
      std::printf("[ loop    ] %-18s noise %-4g %5d steps: max diff outputs %.3g, state %.3g; max |w - w0| %.3g\n",
                  v.name.c_str(), noise, steps, worst_out, worst_state, adapted);
    }
  }
}

// For a loop that amplifies any difference in the last bits until it shows, the yardstick is the loop itself:
// the library against a second library controller whose FLS consequents are moved up by 1 ulp before every
// step (ulp-level noise in the FLS output, as between the two implementations; the FLS of the two sides differ
// in their last bits, docs/deploy.md). The generated code must stay within 1e-12 of the library at least half as
// long as that (and every step before), i.e. it differs from the library no more than ulp-level noise would.
struct UlpYardstick {
  double t_ulp = -1.0;   // when 1-ulp noise parts the library from itself (> 1e-12); -1: never
  double t_part = -1.0;  // when the generated code parts from the library; -1: never
  double worst = 0.0;    // largest difference over t <= t_ulp / 2
  int steps = 0;
};

UlpYardstick CompareAgainstUlpNoise(const Variant& v, const LoopOptions& o) {
  UlpYardstick y;
  {
    ControllerState a(v.config), b(v.config);
    ControllerWorkspace wa(v.config), wb(v.config);
    RunLoop(v.config, o, [&](const ControllerInput& in, const double*) {
      const ControllerOutput out_a = Step(v.config, in, &a, &wa);
      for (double& w : b.wbar) w = std::nextafter(w, HUGE_VAL);
      const ControllerOutput out_b = Step(v.config, in, &b, &wb);
      std::string bad;
      CompareOutputs(out_b, out_a, &bad);
      CompareStates(b, a, &bad);
      if (!bad.empty() && y.t_ulp < 0.0) y.t_ulp = in.t;
      return out_a;
    });
  }
  if (y.t_ulp < 0.0) return y;
  Compiled& c = CompiledVariant(v);
  ControllerState state(v.config);
  ControllerWorkspace ws(v.config);
  c.lib->Init();
  const double t_hold = 0.5 * y.t_ulp;
  y.steps = RunLoop(v.config, o, [&](const ControllerInput& in, const double*) {
    const ControllerOutput lib = Step(v.config, in, &state, &ws);
    const ControllerOutput gen = c.lib->Step(in);
    std::string bad;
    const double diff = std::max(CompareOutputs(gen, lib, &bad), CompareStates(c.lib->GetState(), state, &bad));
    if (in.t <= t_hold) {
      y.worst = std::max(y.worst, diff);
      EXPECT_TRUE(bad.empty()) << "t = " << in.t << ": " << bad;
    }
    if (!bad.empty() && y.t_part < 0.0) y.t_part = in.t;
    return lib;
  });
  std::printf("[ ulp     ] %s: 1-ulp consequent noise parts the library from itself (> 1e-12) at t = %.3f s; the "
              "generated code: max diff %.3g over t <= %.3f s, > 1e-12 from t = %.3f s; %d steps\n",
              v.name.c_str(), y.t_ulp, y.worst, t_hold, y.t_part, y.steps);
  return y;
}

TEST(DeployControllerC, PaperPresetAgreesUntilItsOwnInstabilityAmplifiesTheLastBits) {
  // The paper's literal composition is unstable (docs/definitions.md#controller, problem (a); the run ends with a
  // non-finite input at t = 2.32 s), so any difference in the last bits grows until it shows.
  const UlpYardstick y = CompareAgainstUlpNoise(FindVariant("paper"), {});
  ASSERT_GT(y.t_ulp, 0.0);  // the instability does amplify ulp noise within the run
  EXPECT_GT(y.steps, 2000);
  EXPECT_LT(y.steps, 10001);  // the preset diverges, as the simulator reports
}

TEST(DeployControllerC, HoldManifoldLawsAgreeAsLongAsUlpNoiseWould) {
  // The hold_manifold preset, with and without the normalised compensator (u_c = uc / z2): their closed loops
  // part the library from itself under 1-ulp noise within the run (0.36-0.5 s; asserted), so they are held to
  // the paper preset's yardstick rather than to every step of ClosedLoopRunsOfTheCaseStudyAgreeAtEveryStep.
  for (const char* name : {"hold_manifold", "hold_manifold_normalised"}) {
    SCOPED_TRACE(name);
    const UlpYardstick y = CompareAgainstUlpNoise(FindVariant(name), {});
    ASSERT_GT(y.t_ulp, 0.0);
    EXPECT_LT(y.t_ulp, 1.0);
    EXPECT_EQ(y.steps, 10001);  // no divergence: the whole 10 s run
  }
}

TEST(DeployControllerC, GeneratedControllerDrivingItsOwnPlantTracksTheLibraryRun) {
  // Deployment: the generated controller closes its own loop. Its trajectory is compared with the library's at
  // every step; both loops see the same noise sequence.
  const Variant& v = FindVariant("default");
  Compiled& c = CompiledVariant(v);
  LoopOptions o;
  o.measurement_variance = o.process_variance = 0.01;
  std::vector<double> e_lib, u_lib, e_gen, u_gen;
  {
    ControllerState state(v.config);
    ControllerWorkspace ws(v.config);
    RunLoop(v.config, o, [&](const ControllerInput& in, const double* e) {
      const ControllerOutput out = Step(v.config, in, &state, &ws);
      e_lib.insert(e_lib.end(), e, e + 3);
      u_lib.insert(u_lib.end(), out.u, out.u + 2);
      return out;
    });
  }
  c.lib->Init();
  RunLoop(v.config, o, [&](const ControllerInput& in, const double* e) {
    const ControllerOutput out = c.lib->Step(in);
    e_gen.insert(e_gen.end(), e, e + 3);
    u_gen.insert(u_gen.end(), out.u, out.u + 2);
    return out;
  });
  ASSERT_EQ(e_lib.size(), e_gen.size());
  double worst_e = 0.0, worst_u = 0.0;
  for (size_t k = 0; k < e_lib.size(); ++k) worst_e = std::max(worst_e, Diff(e_gen[k], e_lib[k]));
  for (size_t k = 0; k < u_lib.size(); ++k) worst_u = std::max(worst_u, Diff(u_gen[k], u_lib[k]));
  // The trajectories agree to 1e-12. The inputs are compared step by step in the lockstep test above; here
  // they also carry the loop's own sensitivity to the plant's last bits (sigma1' is a difference quotient over
  // Ts = 1e-3 of a noisy measurement), so they are printed rather than held to the per-step tolerance.
  EXPECT_LE(worst_e, kTol);
  std::printf("[ own loop] default, noise 0.01: max diff e %.3g, u %.3g over 10001 steps\n", worst_e, worst_u);
}

TEST(DeployControllerC, ReplaysTheSimulatorsOwnTrajectory) {
  // The simulator's rollout of the case study (no noise, so the measurement is the recorded true state):
  // feeding each recorded sample to the generated step reproduces each recorded output.
  for (const char* preset : {"default"}) {
    SCOPED_TRACE(preset);
    ControllerPreset p;
    ASSERT_TRUE(StringToControllerPreset(preset, &p));
    const ControllerConfig config = MakeControllerConfig(p);
    Scenario scenario;
    RolloutWorkspace ws(config);
    Trajectory trajectory;
    Simulate(config, scenario, &ws, &trajectory);
    ASSERT_EQ(trajectory.rows.size(), static_cast<size_t>(scenario.NumSteps() + 1));
    const Compiled c = Build(config, std::string("replay_") + preset);
    c.lib->Init();
    const UnknownDynamics& plant = *scenario.plant;
  const ErrorDynamics dynamics(plant, *scenario.reference);
    double worst = 0.0;
    int failures = 0;
    for (const TrajectoryRow& row : trajectory.rows) {
      ControllerInput in;
      in.t = row.t;
      in.ref = CaseStudyReferencePtr()->Sample(row.t, &row.zd[2], plant);
      for (int i = 0; i < 3; ++i) in.z[i] = row.z[i];
      std::string bad;
      worst = std::max(worst, CompareOutputs(c.lib->Step(in), row.out, &bad));
      if (!bad.empty() && failures++ < 5) {
        ADD_FAILURE() << "t = " << row.t << ": " << bad;
      }
    }
    std::printf("[ replay  ] %-8s simulator trajectory, %zu steps: max diff %.3g\n", preset, trajectory.rows.size(),
                worst);
  }
}

TEST(DeployControllerC, FloatPrecisionCompilesAndClosesTheLoop) {
  const Variant& v = FindVariant("default");
  CCodeOptions options;
  options.name = "ctrl_float";
  options.precision = CPrecision::kFloat;
  const CCode code = GenerateControllerC(v.config, options);
  CompiledCCode compiled(code);
  for (const std::string& s : UndefinedSymbols(CToolchain(), compiled.object_path())) {
    EXPECT_TRUE(s == "sqrtf" || s == "expf" || s == "logf" || s == "powf" || s == "fabsf" || s == "memcpy" ||
                s == "memset" || s == "_GLOBAL_OFFSET_TABLE_")
        << "needs " << s;  // float calls only: no silent promotion to double
  }
  // Float closes the same loop; its tracking error stays close to the double library's (24-bit arithmetic
  // with Ts = 1e-3 loses about 1e-4 per integrator update; the loop is stable, so it does not accumulate).
  double sq_lib = 0.0, sq_gen = 0.0;
  {
    ControllerState state(v.config);
    ControllerWorkspace ws(v.config);
    RunLoop(v.config, {}, [&](const ControllerInput& in, const double* e) {
      sq_lib += e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
      return Step(v.config, in, &state, &ws);
    });
  }
  compiled.Init();
  RunLoop(v.config, {}, [&](const ControllerInput& in, const double* e) {
    sq_gen += e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    return compiled.Step(in);
  });
  const double rmse_lib = std::sqrt(sq_lib / 10001.0), rmse_gen = std::sqrt(sq_gen / 10001.0);
  EXPECT_NEAR(rmse_gen, rmse_lib, 1e-3 * rmse_lib);
  std::printf("[ float   ] tracking RMSE float %.9g vs double library %.9g\n", rmse_gen, rmse_lib);
}

// The inputs of a short deterministic run: the case-study reference, z a little off it.
std::vector<ControllerInput> SmoothInputs(int n, double ts) {
  const UnknownDynamics& plant = *CaseStudyPlant();
  const double z3d = 0.0;
  std::vector<ControllerInput> inputs(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    ControllerInput& in = inputs[static_cast<size_t>(k)];
    in.t = k * ts;
    in.ref = CaseStudyReferencePtr()->Sample(in.t, &z3d, plant);
    const double off[3] = {0.5 * std::sin(in.t), 0.2 - 0.01 * k, 0.3 * std::cos(3.0 * in.t)};
    for (int i = 0; i < 3; ++i) in.z[i] = in.ref.zd[i] + off[i];
  }
  return inputs;
}

bool AllFinite(const ControllerOutput& o, const ControllerState& s) {
  bool ok = std::isfinite(o.u[0]) && std::isfinite(o.u[1]) && std::isfinite(o.fhat) && std::isfinite(s.uc) &&
            std::isfinite(s.e3_hat) && std::isfinite(s.sigma1_dot);
  for (double w : s.wbar) ok = ok && std::isfinite(w);
  for (double w : s.wlow) ok = ok && std::isfinite(w);
  return ok;
}

// A NaN / infinite measurement or reference is reported by the step's status and replaced by the last finite
// sample: the faulty run equals, bit for bit, a clean run fed those held samples, and its state stays finite.
// Before any finite sample the step outputs 0 and leaves the state as NAME_init set it.
TEST(DeployControllerC, NonFiniteInputsAreHeldAndNeverReachTheState) {
  const Variant& v = FindVariant("default");
  ASSERT_TRUE(v.config.parts.adaptation && v.config.parts.estimator);
  Compiled& c = CompiledVariant(v);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const int n = 60;
  const std::vector<ControllerInput> clean = SmoothInputs(n, v.config.ts);
  std::vector<ControllerInput> faulty = clean, held = clean;
  // (step, what breaks, the status bits expected)
  faulty[20].z[1] = nan;
  faulty[30].ref.ud[0] = inf;
  faulty[35].z[2] = -inf;
  faulty[35].ref.zd[0] = nan;
  faulty[36].z[0] = nan;  // two in a row: both hold step 34's measurement
  faulty[40].ref.zd_dot[2] = nan;
  const std::map<int, int> expected_status = {{20, 1}, {30, 2}, {35, 3}, {36, 1}, {40, 2}};
  // The same run with the held samples written in: what the faulty run must equal.
  std::copy(clean[19].z, clean[19].z + 3, held[20].z);
  std::copy(clean[34].z, clean[34].z + 3, held[35].z);
  std::copy(clean[34].z, clean[34].z + 3, held[36].z);
  held[30].ref = clean[29].ref;
  held[35].ref = clean[34].ref;
  held[40].ref = clean[39].ref;

  std::vector<ControllerOutput> out_faulty, out_held;
  std::vector<ControllerState> state_faulty, state_held;
  c.lib->Init();
  for (int k = 0; k < n; ++k) {
    out_faulty.push_back(c.lib->Step(faulty[static_cast<size_t>(k)]));
    const auto it = expected_status.find(k);
    EXPECT_EQ(c.lib->last_status(), it == expected_status.end() ? 0 : it->second) << "step " << k;
    state_faulty.push_back(c.lib->GetState());
    EXPECT_TRUE(AllFinite(out_faulty.back(), state_faulty.back())) << "step " << k;
  }
  c.lib->Init();
  for (int k = 0; k < n; ++k) {
    out_held.push_back(c.lib->Step(held[static_cast<size_t>(k)]));
    EXPECT_EQ(c.lib->last_status(), 0);
    state_held.push_back(c.lib->GetState());
  }
  for (int k = 0; k < n; ++k) {
    std::string bad;
    EXPECT_EQ(CompareOutputs(out_faulty[static_cast<size_t>(k)], out_held[static_cast<size_t>(k)], &bad), 0.0)
        << "step " << k << ": " << bad;
    EXPECT_EQ(CompareStates(state_faulty[static_cast<size_t>(k)], state_held[static_cast<size_t>(k)], &bad), 0.0)
        << "step " << k << ": " << bad;
  }

  // A NaN before any finite sample: u = 0, the state is NAME_init's.
  c.lib->Init();
  const ControllerState initial = c.lib->GetState();
  ControllerInput first = clean[0];
  first.z[0] = nan;
  const ControllerOutput o = c.lib->Step(first);
  EXPECT_EQ(c.lib->last_status(), 1);
  EXPECT_EQ(o.u[0], 0.0);
  EXPECT_EQ(o.u[1], 0.0);
  std::string bad;
  EXPECT_EQ(CompareStates(c.lib->GetState(), initial, &bad), 0.0) << bad;
}

// The saturation limit: the config's value as NAME_U_MAX_DEFAULT in the header, state.u_max at run time.
TEST(DeployControllerC, SaturationLimitIsInTheHeaderAndSettableAtRunTime) {
  const Variant& v = FindVariant("default");
  ASSERT_TRUE(v.config.parts.saturation);
  Compiled& c = CompiledVariant(v);
  const std::string define = "#define ctrl_default_U_MAX_DEFAULT ";
  const size_t at = c.code.header.find(define);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(std::strtod(c.code.header.c_str() + at + define.size(), nullptr), v.config.u_max);
  EXPECT_EQ(c.code.implementation.find("U_MAX "), std::string::npos);  // no second copy in the .c
  // Far off the reference the default gains ask for more than any limit used here.
  ControllerInput in = SmoothInputs(1, v.config.ts)[0];
  for (double& z : in.z) z += 50.0;
  for (const double limit : {v.config.u_max, 0.25, 3.0}) {
    c.lib->Init();
    if (limit != v.config.u_max) c.lib->SetSaturationLimit(limit);
    const ControllerOutput out = c.lib->Step(in);
    EXPECT_TRUE(out.saturated) << limit;
    EXPECT_EQ(std::max(std::fabs(out.u[0]), std::fabs(out.u[1])), limit);
  }
}

}  // namespace
}  // namespace t3tune
