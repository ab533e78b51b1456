#include "t3tune/deploy/compiled_c_code.hpp"

#include <stdexcept>

#include "t3tune/core/atomic_file.hpp"

namespace t3tune {
namespace {

// The adapter between doubles and NAME_real; its symbols are fixed (t3tune_adapter_*), each shared object is
// loaded RTLD_LOCAL and linked -Bsymbolic, so several compiled codes coexist in one process.
constexpr const char* kFlsAdapter = R"C(#include <stddef.h>

#include "@P@.h"

typedef @P@_real t3tune_adapter_real;
#ifndef @P@_FLS_NUM_RULE_PARAMETERS /* first-order consequents define it: numbers per consequent array */
#define @P@_FLS_NUM_RULE_PARAMETERS @P@_FLS_NUM_RULES
#endif
int t3tune_adapter_num_inputs(void);
int t3tune_adapter_num_rules(void);
int t3tune_adapter_num_consequents(void);
double t3tune_adapter_fls(const double* x, const double* wbar, const double* wlow, double* xu, double* xl);

int t3tune_adapter_num_inputs(void) { return @P@_FLS_NUM_INPUTS; }
int t3tune_adapter_num_rules(void) { return @P@_FLS_NUM_RULES; }
int t3tune_adapter_num_consequents(void) { return @P@_FLS_NUM_RULE_PARAMETERS; }

static t3tune_adapter_real adapter_x[@P@_FLS_NUM_INPUTS];
static t3tune_adapter_real adapter_wbar[@P@_FLS_NUM_RULE_PARAMETERS], adapter_wlow[@P@_FLS_NUM_RULE_PARAMETERS];
static t3tune_adapter_real adapter_xu[@P@_FLS_NUM_RULE_PARAMETERS], adapter_xl[@P@_FLS_NUM_RULE_PARAMETERS];

double t3tune_adapter_fls(const double* x, const double* wbar, const double* wlow, double* xu, double* xl) {
  int i;
  double y;
  for (i = 0; i < @P@_FLS_NUM_INPUTS; ++i) adapter_x[i] = (t3tune_adapter_real)x[i];
  for (i = 0; i < @P@_FLS_NUM_RULE_PARAMETERS; ++i) {
    adapter_wbar[i] = (t3tune_adapter_real)wbar[i];
    adapter_wlow[i] = (t3tune_adapter_real)wlow[i];
  }
  if (xu != NULL && xl != NULL) {
    y = (double)@P@_fls(adapter_x, adapter_wbar, adapter_wlow, adapter_xu, adapter_xl);
    for (i = 0; i < @P@_FLS_NUM_RULE_PARAMETERS; ++i) {
      xu[i] = (double)adapter_xu[i];
      xl[i] = (double)adapter_xl[i];
    }
  } else {
    y = (double)@P@_fls(adapter_x, adapter_wbar, adapter_wlow, NULL, NULL);
  }
  return y;
}
)C";

constexpr const char* kControllerAdapter = R"C(
void t3tune_adapter_init(void);
void t3tune_adapter_set_state(const double* s, int started, const double* wbar, const double* wlow);
void t3tune_adapter_get_state(double* s, int* started, double* wbar, double* wlow);
int t3tune_adapter_step(double t, const double* z, const double* r, double* out, int* saturated);
void t3tune_adapter_replay(const double* in, int n, double* u);

static @P@_state adapter_state;

void t3tune_adapter_init(void) { @P@_init(&adapter_state); }

void t3tune_adapter_set_state(const double* s, int started, const double* wbar, const double* wlow) {
  int l;
  adapter_state.uc = (t3tune_adapter_real)s[0];
  adapter_state.sigma1_prev = (t3tune_adapter_real)s[1];
  adapter_state.sigma1_dot = (t3tune_adapter_real)s[2];
  adapter_state.zeta_prev = (t3tune_adapter_real)s[3];
  adapter_state.e3_hat = (t3tune_adapter_real)s[4];
  adapter_state.u_prev[0] = (t3tune_adapter_real)s[5];
  adapter_state.u_prev[1] = (t3tune_adapter_real)s[6];
  adapter_state.hold_offset = (t3tune_adapter_real)s[7];
  adapter_state.started = started;
  for (l = 0; l < @P@_NUM_CONSEQUENTS; ++l) {
    adapter_state.wbar[l] = (t3tune_adapter_real)wbar[l];
    adapter_state.wlow[l] = (t3tune_adapter_real)wlow[l];
  }
}

void t3tune_adapter_get_state(double* s, int* started, double* wbar, double* wlow) {
  int l;
  s[0] = adapter_state.uc;
  s[1] = adapter_state.sigma1_prev;
  s[2] = adapter_state.sigma1_dot;
  s[3] = adapter_state.zeta_prev;
  s[4] = adapter_state.e3_hat;
  s[5] = adapter_state.u_prev[0];
  s[6] = adapter_state.u_prev[1];
  s[7] = adapter_state.hold_offset;
  *started = adapter_state.started;
  for (l = 0; l < @P@_NUM_CONSEQUENTS; ++l) {
    wbar[l] = adapter_state.wbar[l];
    wlow[l] = adapter_state.wlow[l];
  }
}

static void adapter_reference(const double* r, @P@_reference* ref) {
  int i;
  for (i = 0; i < 3; ++i) ref->zd[i] = (t3tune_adapter_real)r[i];
  for (i = 0; i < 3; ++i) ref->zd_dot[i] = (t3tune_adapter_real)r[3 + i];
  for (i = 0; i < 2; ++i) ref->ud[i] = (t3tune_adapter_real)r[6 + i];
  for (i = 0; i < 2; ++i) ref->ud_dot[i] = (t3tune_adapter_real)r[8 + i];
}

int t3tune_adapter_step(double t, const double* z, const double* r, double* out, int* saturated) {
  @P@_reference ref;
  @P@_output o;
  t3tune_adapter_real zz[3], u[2];
  int i, status;
  for (i = 0; i < 3; ++i) zz[i] = (t3tune_adapter_real)z[i];
  adapter_reference(r, &ref);
  status = @P@_step(&adapter_state, (t3tune_adapter_real)t, zz, &ref, u, &o);
  for (i = 0; i < 2; ++i) {
    out[i] = o.u[i];
    out[2 + i] = o.u_ff[i];
    out[4 + i] = o.u_op[i];
    out[6 + i] = o.u_c[i];
  }
  for (i = 0; i < 3; ++i) out[8 + i] = o.e[i];
  out[11] = o.fhat;
  out[12] = o.sigma1;
  out[13] = o.sigma1_dot;
  out[14] = o.kappa;
  for (i = 0; i < 3; ++i) out[15 + i] = o.e_target[i];
  out[18] = o.uc_gain;
  *saturated = o.saturated;
  return status;
}

void t3tune_adapter_set_u_max(double u_max) { adapter_state.u_max = (t3tune_adapter_real)u_max; }

void t3tune_adapter_replay(const double* in, int n, double* u_out) {
  int k, i;
  @P@_init(&adapter_state);
  for (k = 0; k < n; ++k) {
    const double* row = in + 14 * k;
    @P@_reference ref;
    t3tune_adapter_real zz[3], u[2];
    for (i = 0; i < 3; ++i) zz[i] = (t3tune_adapter_real)row[1 + i];
    adapter_reference(row + 4, &ref);
    @P@_step(&adapter_state, (t3tune_adapter_real)row[0], zz, &ref, u, NULL);
    u_out[2 * k] = u[0];
    u_out[2 * k + 1] = u[1];
  }
}
)C";

std::string Expand(std::string text, const std::string& name) {
  for (size_t pos = text.find("@P@"); pos != std::string::npos; pos = text.find("@P@", pos + name.size())) {
    text.replace(pos, 3, name);
  }
  return text;
}

template <typename F>
F Lookup(const SharedObject& lib, const char* name) {
  return reinterpret_cast<F>(lib.Symbol(name));
}

}  // namespace

struct CompiledCCode::Functions {
  int (*num_inputs)(void) = nullptr;
  int (*num_rules)(void) = nullptr;
  int (*num_consequents)(void) = nullptr;
  double (*fls)(const double*, const double*, const double*, double*, double*) = nullptr;
  void (*init)(void) = nullptr;
  void (*set_state)(const double*, int, const double*, const double*) = nullptr;
  void (*get_state)(double*, int*, double*, double*) = nullptr;
  int (*step)(double, const double*, const double*, double*, int*) = nullptr;
  void (*set_u_max)(double) = nullptr;
  void (*replay)(const double*, int, double*) = nullptr;
};

CompiledCCode::CompiledCCode(const CCode& code, const CToolchain& toolchain)
    : dir_(std::make_unique<ScratchDirectory>("t3tune-c-" + code.name)), fn_(std::make_unique<Functions>()) {
  has_controller_ = code.has_controller;
  const std::string base = dir_->path() + "/";
  WriteCCode(dir_->path(), code, false);
  source_path_ = base + code.SourceFileName();
  object_path_ = base + code.name + ".o";
  const std::string adapter_c = base + "t3tune_adapter.c", adapter_o = base + "t3tune_adapter.o";
  WriteFileAtomic(adapter_c, Expand(std::string(kFlsAdapter) + (has_controller_ ? kControllerAdapter : ""), code.name));
  CompileCObject(toolchain, source_path_, object_path_);
  CompileCObject(toolchain, adapter_c, adapter_o);
  const std::string so = base + code.name + ".so";
  LinkSharedObject(toolchain, {object_path_, adapter_o}, so);
  lib_ = std::make_unique<SharedObject>(so);
  using Fn = Functions;
  fn_->num_inputs = Lookup<decltype(Fn::num_inputs)>(*lib_, "t3tune_adapter_num_inputs");
  fn_->num_rules = Lookup<decltype(Fn::num_rules)>(*lib_, "t3tune_adapter_num_rules");
  fn_->num_consequents = Lookup<decltype(Fn::num_consequents)>(*lib_, "t3tune_adapter_num_consequents");
  fn_->fls = Lookup<decltype(Fn::fls)>(*lib_, "t3tune_adapter_fls");
  if (has_controller_) {
    fn_->init = Lookup<decltype(Fn::init)>(*lib_, "t3tune_adapter_init");
    fn_->set_state = Lookup<decltype(Fn::set_state)>(*lib_, "t3tune_adapter_set_state");
    fn_->get_state = Lookup<decltype(Fn::get_state)>(*lib_, "t3tune_adapter_get_state");
    fn_->step = Lookup<decltype(Fn::step)>(*lib_, "t3tune_adapter_step");
    fn_->set_u_max = Lookup<decltype(Fn::set_u_max)>(*lib_, "t3tune_adapter_set_u_max");
    fn_->replay = Lookup<decltype(Fn::replay)>(*lib_, "t3tune_adapter_replay");
    // NAME_init once, so a caller that only sets the ControllerState fields (SetState) still has the fields
    // beyond them (the saturation limit, the held inputs) as a deployment would.
    fn_->init();
  }
  num_inputs_ = fn_->num_inputs();
  num_rules_ = fn_->num_rules();
  num_consequents_ = fn_->num_consequents();
}

CompiledCCode::~CompiledCCode() = default;

double CompiledCCode::Fls(const double* x, const double* wbar, const double* wlow, double* xi_upper,
                          double* xi_lower) const {
  return fn_->fls(x, wbar, wlow, xi_upper, xi_lower);
}

void CompiledCCode::RequireController() const {
  if (!has_controller_) throw std::logic_error("CompiledCCode: the code has no controller (GenerateFlsC output)");
}

void CompiledCCode::Init() {
  RequireController();
  fn_->init();
}

void CompiledCCode::SetState(const ControllerState& s) {
  RequireController();
  if (s.wbar.size() != static_cast<size_t>(num_consequents_) || s.wlow.size() != static_cast<size_t>(num_consequents_)) {
    throw std::invalid_argument("CompiledCCode::SetState: expected " + std::to_string(num_consequents_) +
                                " consequents, got " + std::to_string(s.wbar.size()));
  }
  const double scalars[8] = {s.uc,     s.sigma1_prev, s.sigma1_dot, s.zeta_prev,
                             s.e3_hat, s.u_prev[0],   s.u_prev[1],  s.hold_offset};
  fn_->set_state(scalars, s.started ? 1 : 0, s.wbar.data(), s.wlow.data());
}

ControllerState CompiledCCode::GetState() const {
  RequireController();
  ControllerState s;
  s.wbar.resize(static_cast<size_t>(num_consequents_));
  s.wlow.resize(static_cast<size_t>(num_consequents_));
  double scalars[8];
  int started = 0;
  fn_->get_state(scalars, &started, s.wbar.data(), s.wlow.data());
  s.uc = scalars[0];
  s.sigma1_prev = scalars[1];
  s.sigma1_dot = scalars[2];
  s.zeta_prev = scalars[3];
  s.e3_hat = scalars[4];
  s.u_prev[0] = scalars[5];
  s.u_prev[1] = scalars[6];
  s.hold_offset = scalars[7];
  s.started = started != 0;
  return s;
}

ControllerOutput CompiledCCode::Step(const ControllerInput& in) {
  RequireController();
  const ReferenceSample& r = in.ref;
  const double ref[10] = {r.zd[0],     r.zd[1],     r.zd[2], r.zd_dot[0], r.zd_dot[1],
                          r.zd_dot[2], r.ud[0],     r.ud[1], r.ud_dot[0], r.ud_dot[1]};
  double o[19];
  int saturated = 0;
  last_status_ = fn_->step(in.t, in.z, ref, o, &saturated);
  ControllerOutput out;
  for (int i = 0; i < 2; ++i) {
    out.u[i] = o[i];
    out.u_ff[i] = o[2 + i];
    out.u_op[i] = o[4 + i];
    out.u_c[i] = o[6 + i];
  }
  for (int i = 0; i < 3; ++i) out.e[i] = o[8 + i];
  out.fhat = o[11];
  out.sigma1 = o[12];
  out.sigma1_dot = o[13];
  out.kappa = o[14];
  for (int i = 0; i < 3; ++i) out.e_target[i] = o[15 + i];
  out.uc_gain = o[18];
  out.saturated = saturated != 0;
  return out;
}

void CompiledCCode::SetSaturationLimit(double u_max) {
  RequireController();
  fn_->set_u_max(u_max);
}

void CompiledCCode::Replay(const double* inputs, int n, double* u) {
  RequireController();
  fn_->replay(inputs, n, u);
}

}  // namespace t3tune
