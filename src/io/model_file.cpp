#include "t3tune/io/model_file.hpp"

#include "t3tune/core/json_file.hpp"
#include "t3tune/core/input_error.hpp"

namespace t3tune {
namespace {

using nlohmann::json;

const json& Require(const json& obj, const char* key, const std::string& source, const std::string& prefix) {
  auto it = obj.find(key);
  if (it == obj.end()) throw InputError::AtKey(source, prefix + key, "missing");
  return *it;
}

std::vector<double> NumberArray(const json& v, const std::string& source, const std::string& key) {
  if (!v.is_array()) throw InputError::AtKey(source, key, "expected an array of numbers");
  std::vector<double> out;
  out.reserve(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number()) {
      throw InputError::AtKey(source, key + "[" + std::to_string(i) + "]", "expected a number, got " + v[i].dump());
    }
    out.push_back(v[i].get<double>());
  }
  return out;
}

// Format 2 adds the consequent order and the output reading (docs/formats.md#model-file). A model that uses
// neither (constant consequents, the own-level reading) is written as format 1, so its bytes do not change.
bool NeedsFormat2(const FlsModel& m) {
  return m.consequent_order != ConsequentOrder::kConstant || m.output_reading != OutputReading::kOwnLevel;
}

void ReadFormat2Keys(const json& j, bool format2, const std::string& source, FlsModel* m) {
  for (const char* key : {"consequents", "output_reading"}) {
    if (!format2 && j.contains(key)) {
      throw InputError::AtKey(source, key, std::string("needs \"format\": \"") + kModelFormat2 + "\"");
    }
  }
  if (!format2) return;
  auto it = j.find("consequents");
  if (it != j.end() && (!it->is_string() || !StringToConsequentOrder(it->get<std::string>(), &m->consequent_order))) {
    throw InputError::AtKey(source, "consequents", "expected one of " + ConsequentOrderNames() + ", got " + it->dump());
  }
  it = j.find("output_reading");
  if (it != j.end() && (!it->is_string() || !StringToOutputReading(it->get<std::string>(), &m->output_reading))) {
    throw InputError::AtKey(source, "output_reading", "expected one of " + OutputReadingNames() + ", got " + it->dump());
  }
}

}  // namespace

FlsModel ModelFromJson(const json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source + ": expected a JSON object");
  const json& format = Require(j, "format", source, "");
  const bool format2 = format.is_string() && format.get<std::string>() == kModelFormat2;
  if (!format.is_string() || (format.get<std::string>() != kModelFormat && !format2)) {
    throw InputError::AtKey(source, "format", std::string("expected \"") + kModelFormat + "\" or \"" + kModelFormat2 +
                                                  "\", got " + format.dump());
  }
  FlsModel m;
  ReadFormat2Keys(j, format2, source, &m);
  const json& type = Require(j, "type", source, "");
  if (!type.is_string() || !StringToFlsType(type.get<std::string>(), &m.type)) {
    throw InputError::AtKey(source, "type", "expected \"t1\", \"t2\" or \"t3\", got " + type.dump());
  }
  const json& inputs = Require(j, "inputs", source, "");
  if (!inputs.is_array()) throw InputError::AtKey(source, "inputs", "expected an array");
  for (size_t i = 0; i < inputs.size(); ++i) {
    const std::string key = "inputs[" + std::to_string(i) + "]";
    const json& in = inputs[i];
    if (!in.is_object()) throw InputError::AtKey(source, key, "expected an object");
    FlsInput input;
    const json& name = Require(in, "name", source, key + ".");
    if (!name.is_string()) throw InputError::AtKey(source, key + ".name", "expected a string");
    input.name = name.get<std::string>();
    input.centres = NumberArray(Require(in, "centres", source, key + "."), source, key + ".centres");
    input.upper_widths = NumberArray(Require(in, "upper_widths", source, key + "."), source, key + ".upper_widths");
    input.lower_widths = NumberArray(Require(in, "lower_widths", source, key + "."), source, key + ".lower_widths");
    m.inputs.push_back(std::move(input));
  }
  const json& slices = Require(j, "slices", source, "");
  if (!slices.is_array()) throw InputError::AtKey(source, "slices", "expected an array of [al, au] pairs");
  for (size_t k = 0; k < slices.size(); ++k) {
    const std::string key = "slices[" + std::to_string(k) + "]";
    std::vector<double> pair = NumberArray(slices[k], source, key);
    if (pair.size() != 2) throw InputError::AtKey(source, key, "expected [al, au], got " + slices[k].dump());
    m.slices.push_back({pair[0], pair[1]});
  }
  const json& rules = Require(j, "rules", source, "");
  if (!rules.is_object()) throw InputError::AtKey(source, "rules", "expected an object with upper and lower");
  m.upper_rules = NumberArray(Require(rules, "upper", source, "rules."), source, "rules.upper");
  m.lower_rules = NumberArray(Require(rules, "lower", source, "rules."), source, "rules.lower");
  std::string why;
  if (!m.IsValid(&why)) throw InputError(source + ": " + why);
  return m;
}

json ModelToJson(const FlsModel& m) {
  json j;
  j["format"] = NeedsFormat2(m) ? kModelFormat2 : kModelFormat;
  j["type"] = FlsTypeToString(m.type);
  if (NeedsFormat2(m)) {
    j["consequents"] = ConsequentOrderToString(m.consequent_order);
    j["output_reading"] = OutputReadingToString(m.output_reading);
  }
  j["inputs"] = json::array();
  for (const FlsInput& in : m.inputs) {
    j["inputs"].push_back(
        {{"name", in.name}, {"centres", in.centres}, {"upper_widths", in.upper_widths}, {"lower_widths", in.lower_widths}});
  }
  j["slices"] = json::array();
  for (const FlsSlice& s : m.slices) j["slices"].push_back({s.lower_level, s.upper_level});
  j["rules"] = {{"upper", m.upper_rules}, {"lower", m.lower_rules}};
  return j;
}

FlsModel ReadModelFile(const std::string& path) { return ModelFromJson(ReadJsonFile(path), path); }

void WriteModelFile(const std::string& path, const FlsModel& model) {
  std::string why;
  if (!model.IsValid(&why)) throw InputError(path + ": refusing to write an invalid model: " + why);
  WriteJsonFileAtomic(path, ModelToJson(model));
}

}  // namespace t3tune
