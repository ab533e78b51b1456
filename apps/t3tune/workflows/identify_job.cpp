#include "workflows/identify_job.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_node.hpp"
#include "t3tune/io/unicycle_log.hpp"
#include "t3tune/tune/tune_checkpoint.hpp"

namespace t3tune {
namespace {

// JSON has no infinity or NaN; a fold's RMSE may be either, and the table prints them apart.
nlohmann::json ExactNumbers(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double d : v) {
    a.push_back(std::isfinite(d) ? nlohmann::json(d) : nlohmann::json(std::isnan(d) ? "nan" : d > 0 ? "inf" : "-inf"));
  }
  return a;
}

std::vector<double> ExactNumbersFrom(const JsonNode& node) {
  std::vector<double> v;
  for (size_t i = 0; i < node.Size(); ++i) {
    const JsonNode e = node.Element(i);
    if (e.value().is_number()) {
      v.push_back(e.Number());
      continue;
    }
    const std::string s = e.value().is_string() ? e.value().get<std::string>() : "";
    if (s == "inf" || s == "-inf" || s == "nan") {
      v.push_back(s == "nan" ? std::nan("") : (s == "inf" ? HUGE_VAL : -HUGE_VAL));
    } else {
      e.Fail("expected a number, \"inf\", \"-inf\" or \"nan\"");
    }
  }
  return v;
}

nlohmann::json FitKeyJson(const SelectionFitKey& k) {
  return {{"type", FlsTypeToString(k.group.type)},
          {"mfs", k.group.mfs},
          {"regularisation", k.group.regularisation},
          {"method", IdentMethodToString(k.group.method)},
          {"consequents", ConsequentOrderToString(k.group.consequents)}};
}

// The progress file as SelectModel's store: made (the recorded fits read and checked, nothing written) before
// the data are prepared; Begin() then sets the file up just before the fits, each of which Store appends as
// one synced line.
class SelectionProgressFile : public SelectionProgress {
 public:
  explicit SelectionProgressFile(const SelectProgressOptions& o) : path_(o.path) {
    namespace fs = std::filesystem;
    source_ = o.resume && !fs::exists(o.path) && !o.finished_path.empty() && fs::exists(o.finished_path)
                  ? o.finished_path
                  : o.path;
    if (!o.resume || !fs::exists(source_)) {
      appender_.StartNewWithHeader(path_, {{"format", kSelectionProgressFormat}, {"identity", o.identity}});
      return;
    }
    resumed_ = true;
    const ChainedLines read = ReadChainedLines(ReadFileToString(source_), source_, kSelectionProgressFormat);
    for (size_t k = 0; k < read.lines.size(); ++k) {
      const std::string where = source_ + ":" + std::to_string(k + 1);
      const JsonNode line(read.lines[k], "", where);
      if (k == 0) {
        line.CheckKeys({"checksum", "format", "identity"});
        const nlohmann::json& theirs = read.lines[0].at("identity");
        const std::string key = FirstIdentityDifference(theirs, o.identity);
        if (key.empty()) continue;
        std::string what = key == "log" ? "written by a selection on another log (its contents differ)"
                                        : "written by a selection with other options";
        if (key == "options" && theirs.contains("options")) {
          const std::string option = FirstIdentityDifference(theirs.at("options"), o.identity.at("options"));
          if (!option.empty()) what += " (" + option + " differs)";
        }
        line.FailKey("identity." + key, what + "; rerun without --resume");
      }
      line.CheckKeys({"checksum", "group", "fold", "held_out_rmse", "seconds"});
      Recorded r;
      r.line = where;
      r.fit.held_out_rmse = ExactNumbersFrom(line.Get("held_out_rmse"));
      r.fit.seconds = ExactNumbersFrom(line.Get("seconds"));
      if (r.fit.seconds.size() != r.fit.held_out_rmse.size()) {
        line.Get("seconds").Fail("expected one entry per stage (" + std::to_string(r.fit.held_out_rmse.size()) + ")");
      }
      const std::string id = Id(read.lines[k].at("group"), line.Get("fold").Integer(0, 1000000));
      if (!recorded_.emplace(id, r).second) line.Get("group").Fail("this (group, fold) is recorded twice");
    }
    appender_.Continue(path_, read.valid_bytes, read.last_checksum);
  }

  // A new selection clears a killed run's leftover (its first fit then writes the file whole); a resumed one
  // continues a finished run's file in `path` (a copy: the finished outputs stay as they are until the end).
  void Begin() {
    if (!resumed_) {
      std::filesystem::remove(path_);
    } else if (source_ != path_) {
      WriteFileAtomic(path_, ReadFileToString(source_));
    }
  }

  bool Load(const SelectionFitKey& key, SelectionFoldFit* fit) override {
    const auto it = recorded_.find(Id(FitKeyJson(key), key.fold));
    if (it == recorded_.end()) return false;
    if (it->second.fit.held_out_rmse.size() != static_cast<size_t>(key.num_stages)) {
      throw InputError(it->second.line + ": held_out_rmse: expected " + std::to_string(key.num_stages) +
                       " entries (one per stage of the group's nested fit); rerun without --resume");
    }
    *fit = it->second.fit;
    ++loaded_;
    return true;
  }

  void Store(const SelectionFitKey& key, const SelectionFoldFit& fit) override {
    appender_.AddLine({{"group", FitKeyJson(key)},
                       {"fold", key.fold},
                       {"held_out_rmse", ExactNumbers(fit.held_out_rmse)},
                       {"seconds", ExactNumbers(fit.seconds)}});
    appender_.Flush(0.0, false);
  }

  long loaded() const { return loaded_; }

 private:
  struct Recorded {
    std::string line;  // FILE:LINE, for messages
    SelectionFoldFit fit;
  };
  static std::string Id(const nlohmann::json& group, long fold) { return group.dump() + "/" + std::to_string(fold); }

  std::string path_, source_;
  CheckpointAppender appender_;
  std::map<std::string, Recorded> recorded_;
  bool resumed_ = false;
  long loaded_ = 0;
};

}  // namespace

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
                       const std::string& model_path, const std::string& table_path,
                       const SelectProgressOptions& progress) {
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
  std::unique_ptr<SelectionProgressFile> store;
  if (!progress.path.empty()) {
    store = std::make_unique<SelectionProgressFile>(progress);  // a file to resume is checked here
    o.progress = store.get();
  }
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
  if (store != nullptr) store->Begin();
  job.result = SelectModel(data, o);
  if (store != nullptr) job.fits_recorded = store->loaded();
  job.report = job.result.ToJson();
  job.report["model"] = model_path;
  job.report["table"] = table_path;
  return job;
}

}  // namespace t3tune
