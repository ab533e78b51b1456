#include "t3tune/deploy/fls_c_generator.hpp"

#include <stdexcept>

#include "c_emitter.hpp"
#include "t3tune/fuzzy/fls_layout.hpp"

namespace t3tune {

CCode GenerateFlsC(const FlsModel& model, const CCodeOptions& options) {
  std::string why;
  if (!model.IsValid(&why)) throw std::invalid_argument("GenerateFlsC: invalid model: " + why);
  const deploy_internal::CEmitter e(options);
  const FlsLayout layout(model);
  // The consequent arrays: one number per rule, or RULE_TERMS per rule for first-order consequents.
  const std::string rule_count = layout.FirstOrder() ? "@P@_FLS_NUM_RULE_PARAMETERS" : "@P@_FLS_NUM_RULES";
  CCode code;
  code.name = options.name;
  const std::string guard = options.name + "_H_";
  code.header = e.Banner(code.HeaderFileName() + ": an FLS with its numbers baked in.") + "#ifndef " + guard +
                "\n#define " + guard + "\n\n#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n" + e.RealTypedef() + "\n" +
                deploy_internal::FlsHeaderPart(e, layout) +
                e.Expand("/* The model's consequents (rules.upper, rules.lower of its file). */\n"
                         "extern const @P@_real @P@_upper_rules[" + rule_count + "];\n"
                         "extern const @P@_real @P@_lower_rules[" + rule_count + "];\n") +
                "\n#ifdef __cplusplus\n}\n#endif\n\n#endif /* " + guard + " */\n";
  code.implementation = e.ImplementationPreamble() + deploy_internal::FlsImplementationPart(e, model, layout) +
                        e.Expand("\nconst @P@_real @P@_upper_rules[" + rule_count + "] = ") +
                        e.RealList(model.upper_rules) + ";\n" +
                        e.Expand("const @P@_real @P@_lower_rules[" + rule_count + "] = ") +
                        e.RealList(model.lower_rules) + ";\n";
  return code;
}

}  // namespace t3tune
