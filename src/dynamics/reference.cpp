#include "t3tune/dynamics/reference.hpp"

namespace t3tune {

ReferenceSample CaseStudyReference::SampleGiven(double t, const double* s, double f_zd) const {
  ReferenceSample r;
  Kinematics(t, s, r.zd, r.ud);
  r.ud_dot[0] = -5.0 * r.ud[0];
  r.ud_dot[1] = -2.0 * r.ud[1];
  r.zd_dot[0] = r.ud[0];
  r.zd_dot[1] = r.ud[1];
  StateDerivative(t, s, r.zd, r.ud, f_zd, &r.zd_dot[2]);
  return r;
}

double CaseStudyReference::CaseStudyZ3d(double t) {
  // z3d' = z3d + g(t), g = z1d + z2d^2 + z2d u1d = 0.45 - 0.5 e^{-2t} + 0.25 e^{-4t} + 0.3 e^{-5t} - 0.5 e^{-7t}.
  static const double kCoef[5] = {0.45, -0.5, 0.25, 0.3, -0.5};
  static const double kRate[5] = {0.0, 2.0, 4.0, 5.0, 7.0};
  const double et = std::exp(t);
  double z = 0.0;
  for (int j = 0; j < 5; ++j) z += kCoef[j] * (et - std::exp(-kRate[j] * t)) / (1.0 + kRate[j]);
  return z;
}

const ReferencePtr& CaseStudyReferencePtr() {
  static const ReferencePtr reference = std::make_shared<CaseStudyReference>();
  return reference;
}

}  // namespace t3tune
