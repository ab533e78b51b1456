#include "t3tune/io/scenario_registry.hpp"

#include <stdexcept>

#include "t3tune/core/csv_table.hpp"
#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/dynamics/expression_plant.hpp"
#include "t3tune/dynamics/model_plant.hpp"
#include "t3tune/dynamics/path_reference.hpp"
#include "t3tune/io/model_file.hpp"

namespace t3tune {
namespace {

std::string KindOf(const YamlNode& node, const char* what) {
  if (node.node.IsScalar()) return node.String();
  if (!node.node.IsMap()) node.Fail(std::string("expected a ") + what + " name or a mapping with `kind`");
  if (!node.node["kind"]) node.Fail("missing `kind`");
  return node.Child("kind").String();
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

template <typename F>
std::string KindList(const std::map<std::string, F>& m) {
  std::vector<std::string> names;
  for (const auto& kv : m) names.push_back(kv.first);
  return Join(names);
}

PlantFactory BuiltinFactory(PlantFunction function) {
  return [function](const YamlNode& block, const ScenarioContext& ctx) -> PlantPtr {
    ChainedPlant plant{function, ctx.builtin_disturbance};
    if (block.node.IsMap()) {
      block.CheckKeys({"kind", "disturbance"});
      if (block.node["disturbance"] && ctx.disturbance_given) {
        block.Fail("give the disturbance in the plant block or in scenario.disturbance, not both");
      }
      ForKey(block, "disturbance",
             [&](const YamlNode& v) { plant.disturbance = v.Enum(&StringToDisturbance, DisturbanceNames()); });
    }
    return std::make_shared<BuiltinPlant>(plant);
  };
}

void RefuseScenarioDisturbance(const YamlNode& block, const ScenarioContext& ctx) {
  if (ctx.disturbance_given) block.Fail("scenario.disturbance is for the built-in plants; give d in this block");
}

PlantPtr ExpressionFactory(const YamlNode& block, const ScenarioContext& ctx) {
  block.CheckKeys({"kind", "F", "d"});
  RefuseScenarioDisturbance(block, ctx);
  if (!block.node["F"]) block.Fail("missing `F` (a formula in z1, z2, z3, t, u1, u2)");
  const YamlNode f = block.Child("F");
  const std::string f_text = f.String();
  std::string d_text = "0";
  ForKey(block, "d", [&](const YamlNode& v) { d_text = v.String(); });
  try {
    return std::make_shared<ExpressionPlant>(f_text, d_text);
  } catch (const FormulaError& e) {
    const bool in_f = std::string(e.what()).rfind("F = ", 0) == 0;
    (in_f ? f : block.Child("d")).Fail(e.what());
  }
}

PlantPtr ModelFactory(const YamlNode& block, const ScenarioContext& ctx) {
  block.CheckKeys({"kind", "file"});
  RefuseScenarioDisturbance(block, ctx);
  if (!block.node["file"]) block.Fail("missing `file` (an FLS model file written by t3tune identify)");
  const YamlNode file = block.Child("file");
  const std::string path = ctx.Resolve(file.String());
  FlsModel model = ReadModelFile(path);  // its own messages name the model file
  try {
    return std::make_shared<ModelPlant>(std::move(model), path);
  } catch (const std::invalid_argument& e) {
    file.Fail(path + ": " + e.what());
  }
}

// Shared keys of the path kinds: speed (> 0) and start [x0, y0].
struct PathKeys {
  double speed = 1.0;
  std::array<double, 2> start{{0.0, 0.0}};
};

PathKeys ReadPathKeys(const YamlNode& block) {
  PathKeys k;
  ForKey(block, "speed", [&](const YamlNode& v) { k.speed = v.Positive(); });
  ForKey(block, "start", [&](const YamlNode& v) { k.start = v.Numbers<2>(); });
  return k;
}

template <typename Path>
ReferencePtr WithChart(const YamlNode& block, std::shared_ptr<Path> path) {
  ForKey(block, "chart", [&](const YamlNode& v) {
    const RobotChart* chart = ChartByName(v.String());
    if (chart == nullptr) v.Fail("'" + v.String() + "' is not one of x, heading");
    path->SetChart(*chart);
  });
  return path;
}

ReferencePtr LineFactory(const YamlNode& block, const ScenarioContext&) {
  block.CheckKeys({"kind", "speed", "angle", "start", "chart"});
  const PathKeys k = ReadPathKeys(block);
  double angle = 0.0;
  ForKey(block, "angle", [&](const YamlNode& v) { angle = v.Number(); });
  return WithChart(block, std::make_shared<LinePath>(k.speed, angle, k.start[0], k.start[1]));
}

ReferencePtr LaneChangeFactory(const YamlNode& block, const ScenarioContext&) {
  block.CheckKeys({"kind", "speed", "width", "length", "x_change", "start", "chart"});
  const PathKeys k = ReadPathKeys(block);
  double width = 1.0, length = 1.0, x_change = 5.0;
  ForKey(block, "width", [&](const YamlNode& v) { width = v.Number(); });
  ForKey(block, "length", [&](const YamlNode& v) { length = v.Positive(); });
  ForKey(block, "x_change", [&](const YamlNode& v) { x_change = v.Number(); });
  return WithChart(block, std::make_shared<LaneChangePath>(k.speed, width, length, x_change, k.start[0], k.start[1]));
}

ReferencePtr SinusoidFactory(const YamlNode& block, const ScenarioContext&) {
  block.CheckKeys({"kind", "speed", "amplitude", "wavelength", "start", "chart"});
  const PathKeys k = ReadPathKeys(block);
  double amplitude = 0.5, wavelength = 10.0;
  ForKey(block, "amplitude", [&](const YamlNode& v) { amplitude = v.Number(); });
  ForKey(block, "wavelength", [&](const YamlNode& v) { wavelength = v.Positive(); });
  return WithChart(block, std::make_shared<SinusoidPath>(k.speed, amplitude, wavelength, k.start[0], k.start[1]));
}

ReferencePtr CircleFactory(const YamlNode& block, const ScenarioContext&) {
  block.CheckKeys({"kind", "speed", "radius", "centre", "start_angle", "direction", "chart"});
  const PathKeys k = ReadPathKeys(block);
  double radius = 2.0, start_angle = 0.0;
  std::array<double, 2> centre{{0.0, 0.0}};
  bool clockwise = false;
  ForKey(block, "radius", [&](const YamlNode& v) { radius = v.Positive(); });
  ForKey(block, "centre", [&](const YamlNode& v) { centre = v.Numbers<2>(); });
  ForKey(block, "start_angle", [&](const YamlNode& v) { start_angle = v.Number(); });
  ForKey(block, "direction", [&](const YamlNode& v) {
    const std::string d = v.String();
    if (d != "ccw" && d != "cw") v.Fail("'" + d + "' is not one of ccw, cw");
    clockwise = d == "cw";
  });
  return WithChart(block, std::make_shared<CirclePath>(k.speed, radius, centre[0], centre[1], start_angle, clockwise));
}

ReferencePtr TableFactory(const YamlNode& block, const ScenarioContext& ctx) {
  block.CheckKeys({"kind", "file", "chart"});
  if (!block.node["file"]) block.Fail("missing `file` (a CSV with columns t, x, y)");
  const YamlNode file = block.Child("file");
  const std::string path = ctx.Resolve(file.String());
  const CsvTable table = ReadCsv(path);  // its own messages name the CSV file and line
  const std::vector<double>& t = table.Column("t", path);
  for (size_t k = 1; k < t.size(); ++k) {
    if (!(t[k] > t[k - 1])) throw InputError::AtLine(path, table.line_of_row[k], "t must increase strictly");
  }
  if (t.size() < 4) throw InputError(path + ": a table reference needs at least 4 rows, got " + std::to_string(t.size()));
  std::string chart;
  ForKey(block, "chart", [&](const YamlNode& v) {
    chart = v.String();
    if (ChartByName(chart) == nullptr) v.Fail("'" + chart + "' is not one of x, heading");
  });
  return std::make_shared<TablePath>(t, table.Column("x", path), table.Column("y", path), path, chart);
}

ReferencePtr CaseStudyReferenceFactory(const YamlNode& block, const ScenarioContext&) {
  if (block.node.IsMap()) block.CheckKeys({"kind"});
  return CaseStudyReferencePtr();
}

}  // namespace

std::string ResolveAgainst(const std::string& base_dir, const std::string& path) {
  if (path.empty() || path[0] == '/' || base_dir.empty()) return path;
  return base_dir + "/" + path;
}

ScenarioRegistry::ScenarioRegistry() {
  for (PlantFunction f : {PlantFunction::kCaseStudy, PlantFunction::kMild, PlantFunction::kZero}) {
    plants_[PlantFunctionToString(f)] = BuiltinFactory(f);
  }
  plants_["expression"] = &ExpressionFactory;
  plants_["model"] = &ModelFactory;
  references_["case_study"] = &CaseStudyReferenceFactory;
  references_["line"] = &LineFactory;
  references_["lane_change"] = &LaneChangeFactory;
  references_["sinusoid"] = &SinusoidFactory;
  references_["circle"] = &CircleFactory;
  references_["table"] = &TableFactory;
}

ScenarioRegistry& ScenarioRegistry::Instance() {
  static ScenarioRegistry registry;
  return registry;
}

void ScenarioRegistry::AddPlant(const std::string& kind, PlantFactory factory) { plants_[kind] = std::move(factory); }

void ScenarioRegistry::AddReference(const std::string& kind, ReferenceFactory factory) {
  references_[kind] = std::move(factory);
}

PlantPtr ScenarioRegistry::MakePlant(const YamlNode& node, const ScenarioContext& context) const {
  const std::string kind = KindOf(node, "plant");
  const auto it = plants_.find(kind);
  if (it == plants_.end()) node.Fail("'" + kind + "' is not one of " + PlantKinds());
  return it->second(node, context);
}

ReferencePtr ScenarioRegistry::MakeReference(const YamlNode& node, const ScenarioContext& context) const {
  const std::string kind = KindOf(node, "reference");
  const auto it = references_.find(kind);
  if (it == references_.end()) node.Fail("'" + kind + "' is not one of " + ReferenceKinds());
  return it->second(node, context);
}

std::string ScenarioRegistry::PlantKinds() const { return KindList(plants_); }
std::string ScenarioRegistry::ReferenceKinds() const { return KindList(references_); }

}  // namespace t3tune
