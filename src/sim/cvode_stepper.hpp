// SUNDIALS CVODE (Adams-Moulton with fixed-point iteration: the closed loop is not stiff) wrapped for
// sampled control: each Advance() reinitialises the solver at t0 (the held input changed, so the solution
// is only C0 across samples and CVODE's history must not cross it) and stops exactly at t1.
// All SUNDIALS memory is created once in the constructor; Advance does not allocate.
// Private to src/sim (CVODE is a private dependency of the library).
#pragma once

#include <string>

namespace t3tune {

class CvodeStepper {
 public:
  using Rhs = void (*)(double t, const double* x, double* dx, void* user);

  explicit CvodeStepper(int size);
  ~CvodeStepper();
  CvodeStepper(const CvodeStepper&) = delete;
  CvodeStepper& operator=(const CvodeStepper&) = delete;

  int size() const { return size_; }
  // Forget the step-size history: call at the start of every run, so a reused stepper gives the same bits.
  void Reset() { last_step_ = 0.0; }
  // Integrates x from t0 to t1 in place. On failure returns false and writes CVODE's flag to *reason.
  bool Advance(Rhs rhs, void* user, double t0, double t1, double rtol, double atol, double* x, std::string* reason);

  // Called by CVODE's right-hand-side adapter.
  void Eval(double t, const double* x, double* dx) const { rhs_(t, x, dx, user_); }

 private:
  int size_;
  void* context_ = nullptr;  // SUNContext
  void* vector_ = nullptr;   // N_Vector
  void* solver_ = nullptr;   // SUNNonlinearSolver
  void* memory_ = nullptr;   // CVODE memory
  double last_step_ = 0.0;
  Rhs rhs_ = nullptr;
  void* user_ = nullptr;
};

}  // namespace t3tune
