#include "t3tune/sim/rollout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cvode_stepper.hpp"
#include "reference_tape.hpp"
#include "t3tune/sim/error_dynamics.hpp"
#include "t3tune/sim/noise.hpp"
#include "t3tune/sim/rk4.hpp"

namespace t3tune {
namespace {

// The held-input right-hand side shared by both integrators; with a reference tape (RK4 only) F(zd) of
// evaluation j is read from it.
struct HeldRhs {
  const ErrorDynamics* dynamics;
  double u[2];
  double w;
  long evaluations;
  ReferenceTape* tape;
  void operator()(double t, const double* x, double* dx) {
    if (tape != nullptr) {
      const double f_zd = tape->AtStage(evaluations);
      ++evaluations;
      dynamics->Evaluate(t, x, u, w, &f_zd, dx);
      return;
    }
    ++evaluations;
    (*dynamics)(t, x, u, w, dx);
  }
  static void Call(double t, const double* x, double* dx, void* self) { (*static_cast<HeldRhs*>(self))(t, x, dx); }
};

std::string Format(const char* fmt, double a) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), fmt, a);
  return buf;
}

std::string Format(const char* fmt, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), fmt, a, b);
  return buf;
}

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

// The project's controller given by (config, state, workspace) without owning them: what the tuner's
// rollouts use, so that a rollout copies no config.
class BorrowedFuzzySmcController final : public Controller {
 public:
  BorrowedFuzzySmcController(const ControllerConfig& config, ControllerState* state, ControllerWorkspace* ws)
      : config_(config), state_(state), ws_(ws) {}
  void Reset() override { state_->Reset(config_); }
  ControllerOutput Step(const ControllerInput& in) override { return t3tune::Step(config_, in, state_, ws_); }
  std::unique_ptr<Controller> Clone() const override { return std::make_unique<FuzzySmcController>(config_); }

 private:
  const ControllerConfig& config_;
  ControllerState* state_;
  ControllerWorkspace* ws_;
};

}  // namespace

LoopWorkspace::LoopWorkspace() = default;
LoopWorkspace::~LoopWorkspace() = default;

const UnknownDynamics& LoopWorkspace::PlantFor(const Scenario& scenario) {
  if (scenario.plant.get() != source_.get() || plant_ == nullptr) {
    source_ = scenario.plant;
    plant_ = source_->Clone();
  }
  return *plant_;
}

ReferenceTape* LoopWorkspace::TapeFor(const Scenario& scenario, const UnknownDynamics& plant) {
  if (!use_reference_tape || !ReferenceTape::Applies(scenario)) return nullptr;
  for (size_t i = 0; i < tapes_.size(); ++i) {
    if (tapes_[i]->Matches(scenario)) {
      std::rotate(tapes_.begin() + static_cast<long>(i), tapes_.begin() + static_cast<long>(i) + 1, tapes_.end());
      return tapes_.back().get();
    }
  }
  if (tapes_.size() == kMaxTapes) tapes_.erase(tapes_.begin());
  tapes_.push_back(std::make_unique<ReferenceTape>(scenario, plant));
  return tapes_.back().get();
}

RolloutWorkspace::RolloutWorkspace(const ControllerConfig& config) : state(config), controller(config) {}

RolloutWorkspace::~RolloutWorkspace() = default;

RolloutResult Simulate(const ControllerConfig& config, const Scenario& scenario, RolloutWorkspace* ws,
                       Trajectory* trajectory) {
  if (!ws->controller.Fits(config)) {
    throw std::invalid_argument("RolloutWorkspace was built for an estimator of another size");
  }
  BorrowedFuzzySmcController controller(config, &ws->state, &ws->controller);
  return Simulate(&controller, scenario, ws, trajectory);
}

RolloutResult Simulate(Controller* controller, const Scenario& scenario, LoopWorkspace* ws, Trajectory* trajectory) {
  std::string why;
  if (!scenario.IsValid(&why)) throw std::invalid_argument(why);
  controller->Reset();
  const UnknownDynamics& plant = ws->PlantFor(scenario);
  ReferenceTape* tape = ws->TapeFor(scenario, plant);
  if (tape != nullptr) tape->ResetCounts();
  plant.ResetStatistics();
  const ReferenceTrajectory& reference = *scenario.reference;
  const RobotChart& chart = reference.Chart();
  const bool check_chart = reference.NumStates() == 0;  // a kinematic path: its pose is the robot's
  const ErrorDynamics dynamics(plant, reference, scenario.actuator_time_constant);
  GaussianNoise process(scenario.process_seed, scenario.process_noise_variance);
  GaussianNoise measurement(scenario.measurement_seed, scenario.measurement_noise_variance);
  MetricsAccumulator acc(scenario.ts);
  RolloutResult result;
  if (trajectory != nullptr) {
    trajectory->Clear();
    if (!trajectory->sink) trajectory->rows.reserve(static_cast<size_t>(scenario.NumSteps()) + 1);
  }
  const int size = dynamics.Size();
  if (scenario.integrator == Integrator::kCvode && (ws->cvode == nullptr || ws->cvode->size() != size)) {
    ws->cvode = std::make_unique<CvodeStepper>(size);
  }
  if (scenario.integrator == Integrator::kCvode) ws->cvode->Reset();

  double x[kMaxLoopStateSize];
  const std::array<double, 3> e0 = scenario.InitialError();
  dynamics.InitialState(e0.data(), x);
  HeldRhs rhs{&dynamics, {0.0, 0.0}, 0.0, 0, tape};
  const int n = scenario.NumSteps();
  const int substeps = scenario.SubstepsPerSample();
  const double h = scenario.ts / substeps;
  auto fail = [&](double t, const std::string& reason) {
    result.status = RolloutStatus::kDiverged;
    result.reason = reason;
    result.diverged_time = t;
  };

  for (int k = 0; k <= n; ++k) {
    ThrowIfCancelled(ws->cancel, "simulate");
    const double t = k * scenario.ts;
    const double norm_e = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    bool finite = std::isfinite(norm_e);
    for (int i = 3; i < size; ++i) finite = finite && std::isfinite(x[i]);
    if (!finite) {
      fail(t, Format("non-finite state at t = %.6g", t));
      break;
    }
    if (norm_e > scenario.divergence_bound) {
      fail(t, Format("|e| = %.4g above the bound at t = %.6g", norm_e, t));
      break;
    }
    ControllerInput in;
    in.t = t;
    // F(zd) at t_k, for the reference sample and for the truth below (one evaluation each, as counted).
    const double f_zd_sample = tape != nullptr ? tape->AtSample(k) : reference.PlantAtReference(t, x + 3, plant);
    in.ref = reference.SampleGiven(t, x + 3, f_zd_sample);
    double z[3];
    for (int i = 0; i < 3; ++i) z[i] = in.ref.zd[i] + x[i];
    if (check_chart && !chart.InDomain(z)) {
      fail(t, std::string("left the chart's domain ") + chart.DomainText() + Format(" at t = %.6g", t));
      break;
    }
    for (int i = 0; i < 3; ++i) in.z[i] = in.ref.zd[i] + x[i] + measurement.Next();
    const ControllerOutput out = controller->Step(in);
    if (!AllFinite(out)) {
      fail(t, Format("non-finite controller output at t = %.6g", t));
      break;
    }
    double u_applied[2];
    dynamics.Applied(x, rhs.u, u_applied);
    const double f_zd = tape != nullptr ? tape->AtSample(k) : dynamics.PlantAtReference(t, in.ref.zd, in.ref.ud);
    const double truth = dynamics.Delta(t, in.ref.zd, x, u_applied, f_zd) + dynamics.Disturbance(t, in.ref.zd, x);
    if (!std::isfinite(truth)) {
      fail(t, Format("non-finite plant value F + d at t = %.6g", t));
      break;
    }
    acc.AddSample(x, out.fhat, truth);
    if (trajectory != nullptr) {
      TrajectoryRow row;
      row.t = t;
      for (int i = 0; i < 3; ++i) {
        row.zd[i] = in.ref.zd[i];
        row.e[i] = x[i];
        row.z[i] = z[i];
      }
      row.out = out;
      row.f_true = truth;
      row.pose = chart.ChainedToPose(z);
      row.pose_d = chart.ChainedToPose(in.ref.zd);
      chart.ChainedToUnicycle(z, out.u, &row.v, &row.omega);
      trajectory->Add(row);
    }
    if (k == n) break;
    acc.AddInput(out.u, out.saturated);

    rhs.u[0] = out.u[0];
    rhs.u[1] = out.u[1];
    rhs.w = process.Next();
    if (scenario.integrator == Integrator::kRk4) {
      for (int j = 0; j < substeps; ++j) Rk4Step(rhs, t + j * h, h, x, size);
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
  if (tape != nullptr) plant.CountEvaluations(tape->used(), tape->outside_used());
  result.model_extrapolation = plant.ExtrapolationFraction();
  return result;
}

}  // namespace t3tune
