#include "t3tune/core/json_node.hpp"

#include <cmath>
#include <limits>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/quote.hpp"

namespace t3tune {

void JsonNode::Fail(const std::string& what) const {
  if (path_.empty()) throw InputError(*source_ + ": " + what);
  throw InputError::AtKey(*source_, path_, what);
}

void JsonNode::FailKey(const std::string& key, const std::string& what) const {
  throw InputError::AtKey(*source_, ChildPath(KeyForMessage(key)), what);
}

std::string JsonNode::Brief(const nlohmann::json& v) {
  // dump() replaces invalid UTF-8 rather than throwing; EscapeForMessage keeps it printable and short.
  return EscapeForMessage(v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), 40);
}

bool JsonNode::Has(const std::string& key) const { return value_->is_object() && value_->contains(key); }

JsonNode JsonNode::Get(const std::string& key) const {
  if (!value_->is_object()) Fail("expected a JSON object, got " + Brief(*value_));
  const auto it = value_->find(key);
  if (it == value_->end()) FailKey(key, "missing");
  return JsonNode(*it, ChildPath(KeyForMessage(key)), *source_);
}

void JsonNode::CheckKeys(const std::set<std::string>& allowed) const {
  if (!value_->is_object()) Fail("expected a JSON object, got " + Brief(*value_));
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    if (allowed.count(it.key()) == 0) FailKey(it.key(), "unknown key");
  }
}

std::string JsonNode::CheckFormat(const std::vector<std::string>& accepted) const {
  std::string expected;
  for (size_t i = 0; i < accepted.size(); ++i) {
    expected += (i == 0 ? "" : i + 1 == accepted.size() ? " or " : ", ") + ("\"" + accepted[i] + "\"");
  }
  if (!value_->is_object()) Fail("expected a JSON object (a file of format " + expected + ")");
  if (!Has("format")) FailKey("format", "missing (expected " + expected + ")");
  const JsonNode format = Get("format");
  for (const std::string& a : accepted) {
    if (format.value().is_string() && format.value().get<std::string>() == a) return a;
  }
  format.Fail("expected " + expected + ", got " + Brief(format.value()));
}

size_t JsonNode::Size() const {
  if (!value_->is_array()) Fail("expected an array, got " + Brief(*value_));
  return value_->size();
}

JsonNode JsonNode::Element(size_t i) const {
  if (i >= Size()) Fail("expected at least " + std::to_string(i + 1) + " entries");
  return JsonNode((*value_)[i], path_ + "[" + std::to_string(i) + "]", *source_);
}

std::vector<double> JsonNode::Array(double (JsonNode::*element)() const) const {
  if (!value_->is_array()) Fail("expected an array of numbers, got " + Brief(*value_));
  std::vector<double> out;
  out.reserve(value_->size());
  for (size_t i = 0; i < value_->size(); ++i) out.push_back((Element(i).*element)());
  return out;
}

std::vector<double> JsonNode::Numbers() const { return Array(&JsonNode::Number); }

double JsonNode::NumberOrNaN() const {
  if (value_->is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!value_->is_number()) Fail("expected a number or null, got " + Brief(*value_));
  return value_->get<double>();
}

std::vector<double> JsonNode::NumbersOrNaN() const { return Array(&JsonNode::NumberOrNaN); }

std::string JsonNode::String() const {
  if (!value_->is_string()) Fail("expected a string, got " + Brief(*value_));
  return value_->get<std::string>();
}

bool JsonNode::Bool() const {
  if (!value_->is_boolean()) Fail("expected true or false, got " + Brief(*value_));
  return value_->get<bool>();
}

double JsonNode::Number() const {
  if (!value_->is_number()) Fail("expected a number, got " + Brief(*value_));
  const double v = value_->get<double>();
  if (!std::isfinite(v)) Fail("expected a finite number");
  return v;
}

double JsonNode::Positive() const {
  const double v = Number();
  if (!(v > 0.0)) Fail(FormatDouble(v) + " must be finite and > 0");
  return v;
}

long JsonNode::Integer(long lo, long hi) const {
  if (!value_->is_number()) Fail("expected an integer, got " + Brief(*value_));
  const double v = value_->get<double>();
  if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi)) {
    Fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + Brief(*value_));
  }
  return static_cast<long>(v);
}

}  // namespace t3tune
