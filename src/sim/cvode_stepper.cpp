#include "cvode_stepper.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace t3tune {
namespace {

int RhsAdapter(realtype t, N_Vector y, N_Vector ydot, void* self) {
  static_cast<const CvodeStepper*>(self)->Eval(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  return 0;
}

// Non-finite derivatives make CVODE fail its error test repeatedly and report; that is our divergence path.
void SilentErrHandler(int, const char*, const char*, char*, void*) {}

}  // namespace

CvodeStepper::CvodeStepper(int size) : size_(size) {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  context_ = ctx;
  N_Vector y = N_VNew_Serial(size, ctx);
  vector_ = y;
  for (int i = 0; i < size; ++i) NV_Ith_S(y, i) = 0.0;
  void* mem = CVodeCreate(CV_ADAMS, ctx);
  memory_ = mem;
  SUNNonlinearSolver nls = SUNNonlinSol_FixedPoint(y, 0, ctx);
  solver_ = nls;
  if (y == nullptr || mem == nullptr || nls == nullptr || CVodeInit(mem, RhsAdapter, 0.0, y) != CV_SUCCESS ||
      CVodeSetUserData(mem, this) != CV_SUCCESS || CVodeSetNonlinearSolver(mem, nls) != CV_SUCCESS ||
      CVodeSetErrHandlerFn(mem, SilentErrHandler, nullptr) != CV_SUCCESS ||
      CVodeSetMaxNumSteps(mem, 100000) != CV_SUCCESS) {
    throw std::runtime_error("CVODE set-up failed");
  }
}

CvodeStepper::~CvodeStepper() {
  void* mem = memory_;
  if (mem != nullptr) CVodeFree(&mem);
  if (solver_ != nullptr) SUNNonlinSolFree(static_cast<SUNNonlinearSolver>(solver_));
  if (vector_ != nullptr) N_VDestroy(static_cast<N_Vector>(vector_));
  if (context_ != nullptr) {
    SUNContext ctx = static_cast<SUNContext>(context_);
    SUNContext_Free(&ctx);
  }
}

bool CvodeStepper::Advance(Rhs rhs, void* user, double t0, double t1, double rtol, double atol, double* x,
                           std::string* reason) {
  rhs_ = rhs;
  user_ = user;
  N_Vector y = static_cast<N_Vector>(vector_);
  double* yd = N_VGetArrayPointer(y);
  for (int i = 0; i < size_; ++i) yd[i] = x[i];
  int flag = CVodeReInit(memory_, t0, y);
  if (flag == CV_SUCCESS) flag = CVodeSStolerances(memory_, rtol, atol);
  // After a restart CVODE is at order 1; a first step of 1e-3 x the step the previous interval ended with is
  // accepted at once, while CVODE's own estimate is often rejected at tight tolerances (measured: 12.6 instead
  // of 15.7 RHS calls per control period on the case study, bench/sim_bench.cpp).
  // 0 (the first interval of a run) lets CVODE estimate it; the setting persists, so it is always written.
  if (flag == CV_SUCCESS) flag = CVodeSetInitStep(memory_, std::min(0.001 * last_step_, t1 - t0));
  if (flag == CV_SUCCESS) flag = CVodeSetStopTime(memory_, t1);
  realtype tret = t0;
  if (flag == CV_SUCCESS) flag = CVode(memory_, t1, y, &tret, CV_NORMAL);
  if (flag < 0) {
    if (reason != nullptr) {
      char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by SUNDIALS
      *reason = std::string("CVODE failed (") + (name != nullptr ? name : "?") + ")";
      std::free(name);
    }
    return false;
  }
  for (int i = 0; i < size_; ++i) x[i] = yd[i];
  realtype h = 0.0;
  if (CVodeGetLastStep(memory_, &h) == CV_SUCCESS) last_step_ = h;
  return true;
}

}  // namespace t3tune
