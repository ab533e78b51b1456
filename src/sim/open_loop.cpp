#include "t3tune/sim/open_loop.hpp"

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <memory>
#include <stdexcept>

#include "cvode_stepper.hpp"
#include "t3tune/sim/rk4.hpp"

namespace t3tune {
namespace {

struct PlantRhs {
  const UnknownDynamics* plant;
  double u[2];
  long evaluations;
  void operator()(double t, const double* z, double* dz) {
    ++evaluations;
    dz[0] = u[0];
    dz[1] = u[1];
    dz[2] = plant->F(z, t, u) + z[1] * u[0] + plant->D(t, z) + 0.0;
  }
  static void Call(double t, const double* z, double* dz, void* self) { (*static_cast<PlantRhs*>(self))(t, z, dz); }
};

}  // namespace

OpenLoopResult SimulateOpenLoop(const UnknownDynamics& shared_plant, const double* z0, const std::vector<double>& t,
                                const std::vector<double>& u1, const std::vector<double>& u2,
                                const OpenLoopOptions& options) {
  if (t.size() != u1.size() || t.size() != u2.size()) {
    throw std::invalid_argument("SimulateOpenLoop: expected equal sizes, got t " + std::to_string(t.size()) +
                                ", u1 " + std::to_string(u1.size()) + ", u2 " + std::to_string(u2.size()));
  }
  if (!(options.dt > 0.0)) throw std::invalid_argument("OpenLoopOptions::dt must be > 0");
  for (size_t k = 1; k < t.size(); ++k) {
    if (!(t[k] > t[k - 1])) throw std::invalid_argument("SimulateOpenLoop: times must increase");
  }
  OpenLoopResult r;
  if (t.empty()) return r;
  r.z.reserve(t.size());
  double z[3] = {z0[0], z0[1], z0[2]};
  const std::unique_ptr<UnknownDynamics> plant = shared_plant.Clone();  // this call's own scratch
  PlantRhs rhs{plant.get(), {0.0, 0.0}, 0};
  std::unique_ptr<CvodeStepper> cvode;
  if (options.integrator == Integrator::kCvode) cvode = std::make_unique<CvodeStepper>(3);
  r.z.push_back({z[0], z[1], z[2]});
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    rhs.u[0] = u1[k];
    rhs.u[1] = u2[k];
    if (options.integrator == Integrator::kRk4) {
      const double span = t[k + 1] - t[k];
      const int steps = std::max(1, static_cast<int>(std::ceil(span / options.dt - 1e-9)));
      const double h = span / steps;
      for (int j = 0; j < steps; ++j) Rk4Step<3>(rhs, t[k] + j * h, h, z);
    } else if (!cvode->Advance(&PlantRhs::Call, &rhs, t[k], t[k + 1], options.rtol, options.atol, z, &r.reason)) {
      r.ok = false;
      break;
    }
    if (!std::isfinite(z[0]) || !std::isfinite(z[1]) || !std::isfinite(z[2])) {
      r.ok = false;
      char buf[96];
      std::snprintf(buf, sizeof(buf), "non-finite state at t = %.6g", t[k + 1]);
      r.reason = buf;
      break;
    }
    r.z.push_back({z[0], z[1], z[2]});
  }
  r.rhs_evaluations = rhs.evaluations;
  return r;
}

}  // namespace t3tune
