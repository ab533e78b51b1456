#include "t3tune/sim/rollout.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cvode_stepper.hpp"
#include "t3tune/sim/error_dynamics.hpp"
#include "t3tune/sim/noise.hpp"
#include "t3tune/dynamics/reference.hpp"
#include "t3tune/sim/rk4.hpp"

namespace t3tune {
namespace {

// The held-input right-hand side shared by both integrators.
struct HeldRhs {
  const ChainedPlant* plant;
  double u[2];
  double w;
  long evaluations;
  void operator()(double t, const double* x, double* dx) {
    ++evaluations;
    ErrorDynamics(*plant, t, x, u, w, dx);
  }
  static void Call(double t, const double* x, double* dx, void* self) { (*static_cast<HeldRhs*>(self))(t, x, dx); }
};

std::string Format(const char* fmt, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), fmt, a, b);
  return buf;
}

}  // namespace

const char* RolloutStatusToString(RolloutStatus s) { return s == RolloutStatus::kOk ? "ok" : "diverged"; }

RolloutWorkspace::RolloutWorkspace(const ControllerConfig& config) : state(config), controller(config) {}

RolloutWorkspace::~RolloutWorkspace() = default;

namespace {

// Every number the step reports (a clipped u can be finite while an inner part is not): a trajectory row
// is written only when all of them are, so trajectory.csv never holds inf or NaN.
bool AllFinite(const ControllerOutput& o) {
  const double values[] = {o.u[0],    o.u[1],    o.u_ff[0], o.u_ff[1], o.u_op[0], o.u_op[1],      o.u_c[0], o.u_c[1],
                           o.e[0],    o.e[1],    o.e[2],    o.fhat,    o.sigma1,  o.sigma1_dot, o.kappa};
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

RolloutResult Simulate(const ControllerConfig& config, const Scenario& scenario, RolloutWorkspace* ws,
                       Trajectory* trajectory) {
  std::string why;
  if (!scenario.IsValid(&why)) throw std::invalid_argument(why);
  if (!ws->controller.Fits(config)) {
    throw std::invalid_argument("RolloutWorkspace was built for an estimator of another size");
  }
  ControllerConfig const& c = config;
  ws->state.Reset(c);
  const ChainedPlant plant{scenario.function, scenario.disturbance};
  GaussianNoise process(scenario.process_seed, scenario.process_noise_variance);
  GaussianNoise measurement(scenario.measurement_seed, scenario.measurement_noise_variance);
  MetricsAccumulator acc(scenario.ts);
  RolloutResult result;
  if (trajectory != nullptr) {
    trajectory->Clear();
    trajectory->rows.reserve(static_cast<size_t>(scenario.NumSteps()) + 1);
  }
  if (scenario.integrator == Integrator::kCvode && ws->cvode == nullptr) {
    ws->cvode = std::make_unique<CvodeStepper>(kErrorStateSize);
  }
  if (ws->cvode != nullptr) ws->cvode->Reset();

  double x[kErrorStateSize] = {scenario.initial_error[0], scenario.initial_error[1], scenario.initial_error[2], 0.0};
  HeldRhs rhs{&plant, {0.0, 0.0}, 0.0, 0};
  const int n = scenario.NumSteps();
  const int substeps = scenario.SubstepsPerSample();
  const double h = scenario.ts / substeps;
  auto fail = [&](double t, const std::string& reason) {
    result.status = RolloutStatus::kDiverged;
    result.reason = reason;
    result.diverged_time = t;
  };

  for (int k = 0; k <= n; ++k) {
    const double t = k * scenario.ts;
    const double norm_e = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (!std::isfinite(norm_e) || !std::isfinite(x[3])) {
      fail(t, Format("non-finite state at t = %.6g%.0s", t, 0.0));
      break;
    }
    if (norm_e > scenario.divergence_bound) {
      fail(t, Format("|e| = %.4g above the bound at t = %.6g", norm_e, t));
      break;
    }
    ControllerInput in;
    in.t = t;
    in.ref = Reference::Sample(plant, t, x[3]);
    for (int i = 0; i < 3; ++i) in.z[i] = in.ref.zd[i] + x[i] + measurement.Next();
    const ControllerOutput out = Step(c, in, &ws->state, &ws->controller);
    if (!AllFinite(out)) {
      fail(t, Format("non-finite controller output at t = %.6g%.0s", t, 0.0));
      break;
    }
    const double truth = plant.FDifference(in.ref.zd, x) + plant.D(t);
    acc.AddSample(x, out.fhat, truth);
    if (trajectory != nullptr) {
      TrajectoryRow row;
      row.t = t;
      for (int i = 0; i < 3; ++i) {
        row.zd[i] = in.ref.zd[i];
        row.e[i] = x[i];
        row.z[i] = in.ref.zd[i] + x[i];
      }
      row.out = out;
      row.f_true = truth;
      trajectory->rows.push_back(row);
    }
    if (k == n) break;
    acc.AddInput(out.u, out.saturated);

    rhs.u[0] = out.u[0];
    rhs.u[1] = out.u[1];
    rhs.w = process.Next();
    if (scenario.integrator == Integrator::kRk4) {
      for (int j = 0; j < substeps; ++j) Rk4Step<kErrorStateSize>(rhs, t + j * h, h, x);
    } else {
      std::string reason;
      if (!ws->cvode->Advance(&HeldRhs::Call, &rhs, t, (k + 1) * scenario.ts, scenario.cvode_rtol,
                              scenario.cvode_atol, x, &reason)) {
        fail(t, reason + Format(" on [%.6g, %.6g]", t, (k + 1) * scenario.ts));
        break;
      }
    }
  }
  if (!result.diverged()) result.diverged_time = scenario.t_final;
  result.metrics = acc.Finish();
  result.rhs_evaluations = rhs.evaluations;
  return result;
}

}  // namespace t3tune
