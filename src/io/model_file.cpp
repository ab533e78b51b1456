#include "t3tune/io/model_file.hpp"

#include "t3tune/core/json_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_node.hpp"

namespace t3tune {

using nlohmann::json;

namespace {

// Format 2 adds the consequent order and the output reading (docs/formats.md#model-file). A model that uses
// neither (constant consequents, the own-level reading) is written as format 1, so its bytes do not change.
bool NeedsFormat2(const FlsModel& m) {
  return m.consequent_order != ConsequentOrder::kConstant || m.output_reading != OutputReading::kOwnLevel;
}

}  // namespace

FlsModel ModelFromJson(const json& j, const std::string& source) {
  const JsonNode top(j, "", source);
  const bool format2 = top.CheckFormat({kModelFormat, kModelFormat2}) == kModelFormat2;
  FlsModel m;
  for (const char* key : {"consequents", "output_reading"}) {
    if (!format2 && top.Has(key)) top.FailKey(key, std::string("needs \"format\": \"") + kModelFormat2 + "\"");
  }
  if (top.Has("consequents")) m.consequent_order = top.Get("consequents").Enum(&StringToConsequentOrder, ConsequentOrderNames());
  if (top.Has("output_reading")) m.output_reading = top.Get("output_reading").Enum(&StringToOutputReading, OutputReadingNames());
  m.type = top.Get("type").Enum(&StringToFlsType, FlsTypeNames());
  const JsonNode inputs = top.Get("inputs");
  for (size_t i = 0; i < inputs.Size(); ++i) {
    const JsonNode in = inputs.Element(i);
    FlsInput input;
    input.name = in.Get("name").String();
    input.centres = in.Get("centres").Numbers();
    input.upper_widths = in.Get("upper_widths").Numbers();
    input.lower_widths = in.Get("lower_widths").Numbers();
    m.inputs.push_back(std::move(input));
  }
  const JsonNode slices = top.Get("slices");
  for (size_t k = 0; k < slices.Size(); ++k) {
    const JsonNode slice = slices.Element(k);
    const std::vector<double> pair = slice.Numbers();
    if (pair.size() != 2) slice.Fail("expected [al, au], got " + JsonNode::Brief(slice.value()));
    m.slices.push_back({pair[0], pair[1]});
  }
  const JsonNode rules = top.Get("rules");
  m.upper_rules = rules.Get("upper").Numbers();
  m.lower_rules = rules.Get("lower").Numbers();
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
