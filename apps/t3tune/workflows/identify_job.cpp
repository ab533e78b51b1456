#include "workflows/identify_job.hpp"

#include "t3tune/core/input_error.hpp"

namespace t3tune {

IdentifyOptions IdentifyChoices::Resolve() const {
  IdentifyOptions o = identify;
  if (!StringToFlsType(type, &o.type)) throw InputError("--type: expected t1, t2 or t3, got '" + type + "'");
  if (!StringToIdentFrame(frame, &o.frame)) throw InputError("--frame: expected plant or error, got '" + frame + "'");
  if (!StringToIdentMethod(method, &o.method)) {
    throw InputError("--method: expected equation or output, got '" + method + "'");
  }
  if (!StringToRobustLoss(loss, &o.loss)) {
    throw InputError("--loss: expected none, huber, cauchy or soft_l1, got '" + loss + "'");
  }
  if (!StringToIdentDerivatives(derivatives, &o.derivatives)) {
    throw InputError("--derivatives: expected analytic, automatic or numeric, got '" + derivatives + "'");
  }
  o.inputs = inputs;
  o.mfs = mfs;
  std::string why;
  if (!o.IsValid(&why)) throw InputError("identify: " + why);
  return o;
}

nlohmann::json IdentifyChoices::Report(const IdentifySummary& summary, const std::string& model_path) const {
  nlohmann::json report = summary.ToJson();
  report["model"] = model_path;
  report["options"] = {{"type", type}, {"method", method}, {"frame", frame}, {"loss", loss},
                       {"derivatives", derivatives},
                       {"loss_scale", identify.loss_scale}, {"threads", identify.num_threads},
                       {"max_iterations", identify.max_iterations}};
  return report;
}

}  // namespace t3tune
