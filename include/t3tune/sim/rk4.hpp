// Classical fixed-step 4th-order Runge-Kutta for small fixed-size systems, any scalar.
//
//   auto rhs = [&](double t, const T* x, T* dx) { ... };
//   Rk4Step<3>(rhs, t, h, x);        // advances x in place from t to t + h, no allocation
//   Rk4Step(rhs, t, h, x, n);        // the same for a size n <= kRk4MaxSize known at run time (same bits)
#pragma once

#include <array>

namespace t3tune {

// One implementation: scratch arrays of MaxN entries, the first n integrated (components do not mix, so the
// bits of a component do not depend on n or MaxN).
template <int MaxN, typename T, typename Rhs>
inline void Rk4StepUpTo(Rhs&& rhs, double t, double h, T* x, int n) {
  std::array<T, MaxN> k1{}, k2{}, k3{}, k4{}, tmp{};
  rhs(t, x, k1.data());
  for (int i = 0; i < n; ++i) tmp[i] = x[i] + (0.5 * h) * k1[i];
  rhs(t + 0.5 * h, tmp.data(), k2.data());
  for (int i = 0; i < n; ++i) tmp[i] = x[i] + (0.5 * h) * k2[i];
  rhs(t + 0.5 * h, tmp.data(), k3.data());
  for (int i = 0; i < n; ++i) tmp[i] = x[i] + h * k3[i];
  rhs(t + h, tmp.data(), k4.data());
  for (int i = 0; i < n; ++i) x[i] += (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

template <int N, typename T, typename Rhs>
inline void Rk4Step(Rhs&& rhs, double t, double h, T* x) {
  Rk4StepUpTo<N>(rhs, t, h, x, N);
}

constexpr int kRk4MaxSize = 8;

template <typename Rhs>
inline void Rk4Step(Rhs&& rhs, double t, double h, double* x, int n) {
  Rk4StepUpTo<kRk4MaxSize>(rhs, t, h, x, n);
}

}  // namespace t3tune
