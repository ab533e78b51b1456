// Generated C code compiled by the system's C compiler (with the strict flags of CToolchain) and loaded into
// this process, behind the library's own types, so the generated code runs next to the library: parity tests,
// the deploy benchmark, `t3tune export --verify`.
//
//   CCode code = GenerateControllerC(config, options);
//   CompiledCCode compiled(code);                    // write, compile, link a shared object, dlopen it
//   compiled.Init();
//   ControllerOutput out = compiled.Step(in);        // the generated NAME_step, same inputs as t3tune::Step
//   std::vector<std::string> needs = UndefinedSymbols(CToolchain(), compiled.object_path());
//
// A small C adapter, compiled beside the generated file, converts between doubles and NAME_real and holds one
// NAME_state, so one object runs one controller. Not thread-safe. Throws std::runtime_error (with the
// compiler's output) when the code does not compile.
#pragma once

#include <memory>
#include <string>

#include "t3tune/control/controller.hpp"
#include "t3tune/deploy/c_code.hpp"
#include "t3tune/deploy/c_toolchain.hpp"

namespace t3tune {

class CompiledCCode {
 public:
  // Layout of one row of Replay's input: t, z[3], zd[3], zd_dot[3], ud[2], ud_dot[2].
  static constexpr int kReplayStride = 14;

  explicit CompiledCCode(const CCode& code, const CToolchain& toolchain = CToolchain::FromEnvironment());
  ~CompiledCCode();
  CompiledCCode(const CompiledCCode&) = delete;
  CompiledCCode& operator=(const CompiledCCode&) = delete;

  const std::string& object_path() const { return object_path_; }  // the generated NAME.c's own object
  const std::string& source_path() const { return source_path_; }
  int num_inputs() const { return num_inputs_; }
  int num_rules() const { return num_rules_; }
  // Numbers per consequent array: num_rules(), or (inputs + 1) per rule for first-order consequents.
  int num_consequents() const { return num_consequents_; }
  bool has_controller() const { return has_controller_; }

  // NAME_fls; the regressor pointers are both set or both null.
  double Fls(const double* x, const double* wbar, const double* wlow, double* xi_upper = nullptr,
             double* xi_lower = nullptr) const;

  // Controller code only (std::logic_error otherwise).
  void Init();                                // NAME_init
  void SetState(const ControllerState& s);    // every field of ControllerState (wbar/wlow of num_consequents())
  ControllerState GetState() const;
  ControllerOutput Step(const ControllerInput& in);  // NAME_step with its parts
  int last_status() const { return last_status_; }   // what NAME_step returned last (NAME_STATUS_* bits)
  void SetSaturationLimit(double u_max);              // state.u_max = u_max (after Init)
  // NAME_init, then n steps of NAME_step (parts NULL) inside the C code, writing u (n x 2): the generated code
  // timed on its own.
  void Replay(const double* inputs, int n, double* u);

 private:
  struct Functions;
  void RequireController() const;

  std::unique_ptr<ScratchDirectory> dir_;
  std::unique_ptr<SharedObject> lib_;
  std::unique_ptr<Functions> fn_;
  std::string object_path_, source_path_;
  int num_inputs_ = 0, num_rules_ = 0, num_consequents_ = 0;
  bool has_controller_ = false;
  int last_status_ = 0;
};

}  // namespace t3tune
