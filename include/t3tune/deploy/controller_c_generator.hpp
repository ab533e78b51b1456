// C code for one controller step (docs/deploy.md), with the configuration, gains and estimator baked in.
//
//   CCode code = GenerateControllerC(LoadParameterFile("params.json"), options);   // options.name = "ctrl"
//
// What ctrl.h declares (P = the name):
//   typedef double P_real;                           (or float)
//   #define P_TS 0.001                               the control period [s]: call P_step every P_TS
//   typedef struct { P_real zd[3], zd_dot[3], ud[2], ud_dot[2]; } P_reference;   the reference sample
//   typedef struct { ... } P_state;                  integrators, filters, observer, adapted consequents
//   typedef struct { P_real u[2], u_ff[2], u_op[2], u_c[2], e[3], fhat, sigma1, sigma1_dot, kappa;
//                    int saturated; } P_output;       the parts, for logging
//   void P_init(P_state* state);
//   void P_step(P_state* state, P_real t, const P_real z[3], const P_reference* ref, P_real u[2],
//               P_output* parts);                    parts may be NULL
//   P_real P_fls(...);                               the estimator alone (see fls_c_generator.hpp)
// A deployment allocates one P_state (static or on the stack; its size is fixed by the model), calls P_init
// once, then P_step at t = 0, Ts, 2 Ts, ... with the measured z and the reference; u is held for one period.
//
// P_step mirrors t3tune::Step (src/deploy/controller_c_template.hpp) statement by statement, online adaptation
// included. Everything but the FLS gives the same bits; the FLS agrees to a few ulp (fls_c_generator.hpp), so
// in double precision the step agrees with the library to 1e-12 (tests/deploy_controller_c_test.cpp, which
// reports the largest difference seen; docs/deploy.md).
#pragma once

#include "t3tune/control/controller_config.hpp"
#include "t3tune/deploy/c_code.hpp"

namespace t3tune {

// Throws std::invalid_argument when the config fails ControllerConfig::IsValid, the options are invalid, or a
// value does not fit the chosen precision.
CCode GenerateControllerC(const ControllerConfig& config, const CCodeOptions& options);

}  // namespace t3tune
