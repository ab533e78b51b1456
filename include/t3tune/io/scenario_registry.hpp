// The kinds of plants and references a config may name, each mapped to the factory that reads its block:
//
//   scenario:
//     plant: case_study                                   # a built-in by name: case_study | mild | zero
//     plant: {kind: expression, F: "0.8*sin(z1) + 0.3*z2^2", d: "sin(0.1*_pi*t)"}
//     plant: {kind: model, file: model.json}              # an identified FLS model (relative to the config)
//     reference: case_study                               # or {kind: line | lane_change | sinusoid | circle |
//                                                         #     table, ...} (docs/formats.md lists the keys)
//
// A library user adds a kind without editing t3tune:
//   ScenarioRegistry::Instance().AddPlant("my_robot", [](const YamlNode& block, const ScenarioContext& ctx) {
//     block.CheckKeys({"kind", "mass"});  ...  return std::make_shared<MyDynamics>(...);
//   });
// Factories report bad input through the node (YamlNode::Fail: one line naming the file and the key).
#pragma once

#include <functional>
#include <map>
#include <string>

#include "t3tune/dynamics/chained_plant.hpp"
#include "t3tune/dynamics/plant.hpp"
#include "t3tune/dynamics/reference.hpp"
#include "t3tune/io/yaml_node.hpp"

namespace t3tune {

// `path` relative to `base_dir` (the directory of the file that names it); absolute paths and an empty base_dir
// leave it as it is.
std::string ResolveAgainst(const std::string& base_dir, const std::string& path);

struct ScenarioContext {
  std::string base_dir;                                   // relative file names resolve against it
  Disturbance builtin_disturbance = Disturbance::kCaseStudy;  // `scenario.disturbance`, for the built-ins
  bool disturbance_given = false;
  std::string Resolve(const std::string& path) const { return ResolveAgainst(base_dir, path); }
};

using PlantFactory = std::function<PlantPtr(const YamlNode& block, const ScenarioContext& context)>;
using ReferenceFactory = std::function<ReferencePtr(const YamlNode& block, const ScenarioContext& context)>;

class ScenarioRegistry {
 public:
  // The registry with the built-in kinds (plants: case_study, mild, zero, expression, model; references:
  // case_study, line, lane_change, sinusoid, circle, table). Register at start-up, before parallel work.
  static ScenarioRegistry& Instance();

  void AddPlant(const std::string& kind, PlantFactory factory);
  void AddReference(const std::string& kind, ReferenceFactory factory);

  // `node` is a kind's name or a mapping with a `kind` key.
  PlantPtr MakePlant(const YamlNode& node, const ScenarioContext& context) const;
  ReferencePtr MakeReference(const YamlNode& node, const ScenarioContext& context) const;

  std::string PlantKinds() const;      // "case_study, expression, ..." for messages
  std::string ReferenceKinds() const;

 private:
  ScenarioRegistry();
  std::map<std::string, PlantFactory> plants_;
  std::map<std::string, ReferenceFactory> references_;
};

}  // namespace t3tune
