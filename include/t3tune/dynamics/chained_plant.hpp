// The chained-form robot of docs/definitions.md ("Plant and reference") with a pluggable unknown function F and disturbance d:
//
//   z1' = u1,   z2' = u2,   z3' = F(z) + z2*u1 + d(t) + w(t)      (w: process noise, added by the simulator)
//
// Written once, templated on the scalar (double for rollouts, ceres::Jet for output-error identification).
// F and d are chosen by name so scenarios, datasets and configs can select them:
//   F: "case_study"  z1 + z2^2 + z3          (the paper's (61))
//      "mild"        sin(z1) + 0.5*z2^2 - 0.3*z1*z2 + 0.5*tanh(z3)   (bounded growth; datasets and tests)
//      "zero"        0
//   d: "case_study"  sin(0.1*pi*t)
//      "zero"        0
// The controller never sees this object (see control/controller.hpp); only the simulator and data tools do.
#pragma once

#include <cmath>
#include <string>

#include "t3tune/core/enum_names.hpp"

namespace t3tune {

enum class PlantFunction { kCaseStudy, kMild, kZero };
enum class Disturbance { kCaseStudy, kZero };

inline constexpr EnumName<PlantFunction> kPlantFunctionNames[] = {
    {PlantFunction::kCaseStudy, "case_study"}, {PlantFunction::kMild, "mild"}, {PlantFunction::kZero, "zero"}};
T3TUNE_ENUM_FUNCTIONS(PlantFunction, kPlantFunctionNames)
inline constexpr EnumName<Disturbance> kDisturbanceNames[] = {
    {Disturbance::kCaseStudy, "case_study"}, {Disturbance::kZero, "zero"}};
T3TUNE_ENUM_FUNCTIONS(Disturbance, kDisturbanceNames)

struct ChainedPlant {
  PlantFunction function = PlantFunction::kCaseStudy;
  Disturbance disturbance = Disturbance::kCaseStudy;

  template <typename T>
  T F(const T* z) const {
    using std::sin;
    using std::tanh;
    switch (function) {
      case PlantFunction::kCaseStudy: return z[0] + z[1] * z[1] + z[2];
      case PlantFunction::kMild: return sin(z[0]) + 0.5 * z[1] * z[1] - 0.3 * z[0] * z[1] + 0.5 * tanh(z[2]);
      case PlantFunction::kZero: return T(0.0);
    }
    return T(0.0);
  }

  // F(zd + e) - F(zd) without forming z, so the difference keeps full precision when zd3 is large
  // (the case study: z1e + z2e (z2 + z2d) + z3e, docs/definitions.md ("Plant and reference")).
  template <typename T>
  T FDifference(const T* zd, const T* e) const {
    using std::sin;
    using std::tanh;
    switch (function) {
      case PlantFunction::kCaseStudy: return e[0] + e[1] * (2.0 * zd[1] + e[1]) + e[2];
      case PlantFunction::kMild: {
        const T z[3] = {zd[0] + e[0], zd[1] + e[1], zd[2] + e[2]};
        return F(z) - F(zd);
      }
      case PlantFunction::kZero: return T(0.0);
    }
    return T(0.0);
  }

  double D(double t) const {
    return disturbance == Disturbance::kCaseStudy ? std::sin(0.1 * M_PI * t) : 0.0;
  }

  // z' for state z, inputs u, time t, process noise w (held by the caller over the control period).
  template <typename T>
  void Derivative(const T* z, const double* u, double t, double w, T* dz) const {
    dz[0] = T(u[0]);
    dz[1] = T(u[1]);
    dz[2] = F(z) + z[1] * u[0] + D(t) + w;
  }
};

}  // namespace t3tune
