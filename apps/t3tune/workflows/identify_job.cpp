#include "workflows/identify_job.hpp"

#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/io/unicycle_log.hpp"

namespace t3tune {

IdentifyOptions IdentifyChoices::Resolve() const {
  IdentifyOptions o = identify;
  if (!StringToFlsType(type, &o.type)) throw InputError("--type: expected t1, t2 or t3, got '" + type + "'");
  if (frame != "unicycle" && !StringToIdentFrame(frame, &o.frame)) {
    throw InputError("--frame: expected plant, error or unicycle, got '" + frame + "'");
  }
  if (ChartByName(chart) == nullptr) throw InputError("--chart: expected x or heading, got '" + chart + "'");
  if (!wheels.empty() && wheels.size() != 2) throw InputError("--wheels: expected RADIUS,TRACK (two numbers in m)");
  if (!StringToIdentMethod(method, &o.method)) {
    throw InputError("--method: expected equation or output, got '" + method + "'");
  }
  if (!StringToRobustLoss(loss, &o.loss)) {
    throw InputError("--loss: expected none, huber, cauchy or soft_l1, got '" + loss + "'");
  }
  if (!StringToIdentDerivatives(derivatives, &o.derivatives)) {
    throw InputError("--derivatives: expected analytic, automatic or numeric, got '" + derivatives + "'");
  }
  if (!StringToConsequentOrder(consequents, &o.consequents)) {
    throw InputError("--consequents: expected one of " + ConsequentOrderNames() + ", got '" + consequents + "'");
  }
  if (!StringToOutputReading(output_reading, &o.output_reading)) {
    throw InputError("--output-reading: expected one of " + OutputReadingNames() + ", got '" + output_reading + "'");
  }
  o.inputs = inputs;
  o.mfs = mfs;
  std::string why;
  if (!o.IsValid(&why)) throw InputError("identify: " + why);
  return o;
}

IdentLog IdentifyChoices::ReadLog(const std::string& path) const {
  if (frame != "unicycle") return ReadIdentLog(path);
  return LogFromTable(ReadCsv(path), path);
}

IdentLog IdentifyChoices::LogFromTable(const CsvTable& table, const std::string& source) const {
  if (frame != "unicycle") return IdentLogFromTable(table, source, 0);
  UnicycleLogOptions robot;
  robot.chart = ChartByName(chart);
  if (robot.chart == nullptr) throw InputError("--chart: expected x or heading, got '" + chart + "'");
  if (!wheels.empty()) {
    if (wheels.size() != 2) throw InputError("--wheels: expected RADIUS,TRACK (two numbers in m)");
    robot.wheel_speeds = true;
    robot.wheel_radius = wheels[0];
    robot.track_width = wheels[1];
  }
  return ParseIdentLog(FormatCsv(UnicycleLogToChained(table, source, robot)), source);
}

nlohmann::json IdentifyChoices::Report(const IdentifySummary& summary, const std::string& model_path) const {
  nlohmann::json report = summary.ToJson();
  report["model"] = model_path;
  report["options"] = {{"type", type}, {"method", method}, {"frame", frame}, {"loss", loss},
                       {"derivatives", derivatives}, {"consequents", consequents}, {"output_reading", output_reading},
                       {"loss_scale", identify.loss_scale}, {"threads", identify.num_threads},
                       {"max_iterations", identify.max_iterations}};
  return report;
}

SelectJob RunSelectJob(const IdentLog& log, const IdentifyOptions& identify, const SelectionChoices& choices,
                       const std::string& model_path, const std::string& table_path) {
  SelectionOptions o = choices.selection;
  o.base = identify;
  o.num_threads = identify.num_threads;
  o.types.clear();
  for (const std::string& t : choices.types) {
    FlsType type;
    if (!StringToFlsType(t, &type)) throw InputError("--select-types: expected t1, t2 or t3, got '" + t + "'");
    o.types.push_back(type);
  }
  o.consequents = {identify.consequents};
  if (!choices.consequents.empty()) o.consequents.clear();
  for (const std::string& c : choices.consequents) {
    ConsequentOrder order;
    if (!StringToConsequentOrder(c, &order)) {
      throw InputError("--select-consequents: expected one of " + ConsequentOrderNames() + ", got '" + c + "'");
    }
    o.consequents.push_back(order);
  }
  o.methods.clear();
  for (const std::string& m : choices.methods) {
    IdentMethod method;
    if (!StringToIdentMethod(m, &method)) {
      throw InputError("--select-methods: expected equation or output, got '" + m + "'");
    }
    o.methods.push_back(method);
  }
  std::string why;
  if (!o.IsValid(&why)) throw InputError("identify --select: " + why);
  SelectJob job;
  if (identify.choose_half_window) {
    const DifferentiatorWindowChoice choice =
        ChooseDifferentiatorWindow(log, identify.differentiator.degree, {3, 4, 6, 8, 12, 16}, identify.frame);
    o.base.differentiator.half_window_steps = choice.chosen;
  }
  job.half_window = o.base.differentiator.half_window_steps;
  const IdentData data =
      PrepareIdentData(log, o.base.inputs, o.base.differentiator, o.base.split, o.base.frame);
  AssignFolds(data, o, nullptr);  // bad folds fail here, before any fit
  job.result = SelectModel(data, o);
  job.report = job.result.ToJson();
  job.report["model"] = model_path;
  job.report["table"] = table_path;
  return job;
}

}  // namespace t3tune
