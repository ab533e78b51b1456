#include "t3tune/deploy/controller_c_generator.hpp"

#include <stdexcept>

#include "c_emitter.hpp"
#include "controller_c_template.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/deploy/parameter_file.hpp"

namespace t3tune {
namespace {

using deploy_internal::CEmitter;

// The expression of the C step that holds a controller signal (names of controller_c_template.hpp).
const char* SignalExpression(ControllerSignal s) {
  switch (s) {
    case ControllerSignal::kE1: return "e1";
    case ControllerSignal::kE2: return "e2";
    case ControllerSignal::kE3: return "e3";
    case ControllerSignal::kZ1: return "z[0]";
    case ControllerSignal::kZ2: return "z[1]";
    case ControllerSignal::kZ3: return "z[2]";
    case ControllerSignal::kSigma1: return "sigma1";
    case ControllerSignal::kSigma1Dot: return "st->sigma1_dot";
  }
  return "0";
}

std::string UpperCase(std::string s) {
  for (char& c : s) c = (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c;
  return s;
}

std::string Switch(const std::string& name, bool on, const std::string& what) {
  return "#define @P@_CFG_" + name + " " + (on ? "1" : "0") + " /* " + what + " */\n";
}

std::string Header(const CEmitter& e, const ControllerConfig& c, const FlsLayout& layout) {
  const std::string guard = e.name() + "_H_";
  std::string s = e.Banner(e.name() + ".h: one step of the t3tune controller (preset " +
                           ControllerPresetToString(c.preset) + ") with its parameters baked in.");
  s += "#ifndef " + guard + "\n#define " + guard + "\n\n#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
  s += e.RealTypedef();
  s += "\n/* The control period [s]: call @P@_step at t = 0, @P@_TS, 2 @P@_TS, ...; u is held in between. */\n";
  s += "#define @P@_TS " + e.Real(c.ts) + "\n";
  s += "/* The saturation limit |u_i| <= u_max of the config; @P@_init copies it to state->u_max, which may be set\n"
       "   at run time (it is read only when the config saturates the inputs). */\n";
  s += "#define @P@_U_MAX_DEFAULT " + e.Real(c.u_max) + "\n\n";
  s += deploy_internal::FlsHeaderPart(e, layout);
  s += "#define @P@_NUM_RULES @P@_FLS_NUM_RULES\n";
  s += "/* Numbers per consequent array (wbar, wlow and the regressor): one per rule, or @P@_FLS_RULE_TERMS per rule\n"
       "   for first-order consequents (c0, then one slope per input; the adaptation moves every one). */\n";
  s += std::string("#define @P@_NUM_CONSEQUENTS ") +
       (layout.FirstOrder() ? "@P@_FLS_NUM_RULE_PARAMETERS" : "@P@_FLS_NUM_RULES") + "\n";
  s += R"C(

/* The reference at one instant (t3tune docs/definitions.md, section "Plant and reference"): zd, zd', ud, ud'. */
typedef struct {
  @P@_real zd[3];
  @P@_real zd_dot[3];
  @P@_real ud[2];
  @P@_real ud_dot[2];
} @P@_reference;

/* Everything that evolves during a run; @P@_init sets the initial values. */
typedef struct {
  @P@_real uc;          /* compensator integrator */
  @P@_real sigma1_prev; /* for the filtered derivative */
  @P@_real sigma1_dot;  /* filter state */
  @P@_real zeta_prev;
  @P@_real e3_hat;      /* observer of e3 */
  @P@_real hold_offset; /* filtered offset h0 of the hold-manifold target */
  @P@_real u_prev[2];   /* inputs currently applied */
  @P@_real wbar[@P@_NUM_CONSEQUENTS]; /* adapted consequents (upper, lower) */
  @P@_real wlow[@P@_NUM_CONSEQUENTS];
  @P@_real xi_upper[@P@_NUM_CONSEQUENTS]; /* scratch: the FLS regressor of the current step */
  @P@_real xi_lower[@P@_NUM_CONSEQUENTS];
  int started; /* 0 before the first step */
  @P@_real z_last[3];        /* the last finite measurement and reference, held when an input is not finite */
  @P@_reference ref_last;
  int have_input;            /* 0 until the first finite input */
  @P@_real u_max;            /* saturation limit, @P@_U_MAX_DEFAULT after @P@_init; may be changed */
} @P@_state;

/* The parts of one step, for logging. */
typedef struct {
  @P@_real u[2];    /* applied (after saturation) */
  @P@_real u_ff[2]; /* feedforward part */
  @P@_real u_op[2]; /* optimal part */
  @P@_real u_c[2];  /* compensator part */
  @P@_real e[3];    /* measured error z - zd */
  @P@_real e_target[3]; /* the target e* (0 unless tracking_target = hold_manifold) */
  @P@_real uc_gain; /* what the compensator integrator was divided by (1 unless normalised) */
  @P@_real fhat;    /* the estimate of F(z) - F(zd) + d */
  @P@_real sigma1, sigma1_dot, kappa;
  int saturated;   /* some channel was clipped */
} @P@_output;

/* Status of @P@_step (bits). */
#define @P@_STATUS_OK 0
#define @P@_STATUS_BAD_MEASUREMENT 1 /* some z[i] was NaN or infinite: the last finite z was used */
#define @P@_STATUS_BAD_REFERENCE 2   /* some field read of *ref was not finite: the last finite one was used */

void @P@_init(@P@_state* state);
/* One control period: measured z, the reference sample, the time; writes the inputs to u (and the parts to
   *parts unless it is NULL). Reads z[0..2], ref->zd[0..2], ref->ud[0..1] and ref->zd_dot[2]; ref->ud_dot and
   ref->zd_dot[0..1] are not read. Returns @P@_STATUS_OK, or the bits of the non-finite inputs, which were
   replaced by the last finite sample (before any finite sample: u = 0 and the state is unchanged), so the
   adapted consequents and every other state stay finite. */
int @P@_step(@P@_state* state, @P@_real t, const @P@_real z[3], const @P@_reference* ref, @P@_real u[2],
             @P@_output* parts);
)C";
  s += "\n#ifdef __cplusplus\n}\n#endif\n\n#endif /* " + guard + " */\n";
  return e.Expand(s);
}

std::string Implementation(const CEmitter& e, const ControllerConfig& c, const FlsModel& model,
                           const FlsLayout& layout) {
  std::string s = e.ImplementationPreamble();
  s += deploy_internal::FlsImplementationPart(e, model, layout);

  s += "\n/* ---- Controller ---- */\n/* Gains, by name (ControllerGainInfo order). */\nenum {\n";
  std::vector<double> values;
  for (const GainInfo& info : ControllerGainInfo()) {
    s += "  @P@_G_" + UpperCase(info.name) + " = " + std::to_string(static_cast<int>(info.id)) + ",\n";
    values.push_back(c.gains[info.id]);
  }
  s += "  @P@_NUM_GAINS = " + std::to_string(kNumGains) + "\n};\n";
  s += "static const @P@_real @P@_gains[@P@_NUM_GAINS] = {\n";
  for (size_t i = 0; i < values.size(); ++i) {
    s += "    " + e.Real(values[i]) + (i + 1 < values.size() ? "," : " ") + " /* " +
         ControllerGainInfo()[i].name + " */\n";
  }
  s += "};\n";
  const ControllerParts& p = c.parts;
  s += "/* Composition (ControllerConfig). */\n";
  s += Switch("FEEDFORWARD", p.feedforward, "parts.feedforward");
  s += Switch("OPTIMAL", p.optimal, "parts.optimal");
  s += Switch("COMPENSATOR", p.compensator, "parts.compensator");
  s += Switch("ESTIMATOR", p.estimator, "parts.estimator");
  s += Switch("ADAPTATION", p.adaptation, "parts.adaptation");
  s += Switch("SATURATION", p.saturation, "parts.saturation");
  s += Switch("OPTIMAL_BOTH", c.optimal_inputs == OptimalInputs::kBoth,
              std::string("optimal_inputs = ") + OptimalInputsToString(c.optimal_inputs));
  s += Switch("COMPENSATOR_U1", c.compensator_channel == CompensatorChannel::kU1,
              std::string("compensator_channel = ") + CompensatorChannelToString(c.compensator_channel));
  s += Switch("COUPLE_U1", c.couple_u1, "couple_u1");
  s += Switch("COMPENSATOR_ZETA", c.compensator_zeta, "compensator_zeta");
  s += Switch("ANTI_WINDUP", c.anti_windup, "anti_windup");
  s += Switch("SIGMA_DOT_MODEL", c.sigma_dot_source == SigmaDotSource::kModel,
              std::string("sigma_dot_source = ") + SigmaDotSourceToString(c.sigma_dot_source));
  s += Switch("ADAPT_SLIDING_VARIABLE", c.adaptation_signal == AdaptationSignal::kSlidingVariable,
              std::string("adaptation_signal = ") + AdaptationSignalToString(c.adaptation_signal));
  s += Switch("ADAPT_TRACKING_ERROR", c.adaptation_signal == AdaptationSignal::kTrackingError,
              std::string("adaptation_signal = ") + AdaptationSignalToString(c.adaptation_signal));
  s += Switch("COMPENSATOR_NORMALISED", c.compensator_normalised, "compensator_normalised");
  s += Switch("TARGET_HOLD", c.tracking_target == TrackingTarget::kHoldManifold,
              std::string("tracking_target = ") + TrackingTargetToString(c.tracking_target));
  s += Switch("TARGET_PLANT", c.estimator_target == EstimatorTarget::kPlant,
              std::string("estimator_target = ") + EstimatorTargetToString(c.estimator_target));
  s += "/* Initial consequents of the estimator (adapted online in @P@_state). */\n";
  s += "static const @P@_real @P@_initial_upper_rules[@P@_NUM_CONSEQUENTS] = " + e.RealList(model.upper_rules) + ";\n";
  s += "static const @P@_real @P@_initial_lower_rules[@P@_NUM_CONSEQUENTS] = " + e.RealList(model.lower_rules) + ";\n";

  std::string inputs;
  for (size_t i = 0; i < c.estimator.inputs.size(); ++i) {
    inputs += "    x[" + std::to_string(i) + "] = " + SignalExpression(c.estimator.inputs[i]) + ";\n";
  }
  std::string body = deploy_internal::kControllerCTemplate;
  const std::string marker = "@FLS_INPUTS@\n";
  body.replace(body.find(marker), marker.size(), inputs);
  return e.Expand(s) + e.Expand(body);
}

}  // namespace

CCode GenerateControllerC(const ControllerConfig& config, const CCodeOptions& options) {
  std::string why;
  if (!config.IsValid(&why)) throw std::invalid_argument("GenerateControllerC: " + why);
  const CEmitter e(options);
  // The numbers Step reads (estimator.flat) in the structure it uses (estimator.layout).
  const FlsModel model = EstimatorModelInUse(config.estimator);
  const FlsLayout& layout = config.estimator.layout;
  CCode code;
  code.name = options.name;
  code.has_controller = true;
  code.header = Header(e, config, layout);
  code.implementation = Implementation(e, config, model, layout);
  return code;
}

}  // namespace t3tune
