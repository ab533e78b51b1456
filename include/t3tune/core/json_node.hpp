// The checked JSON reader of the written formats (model, parameter and tuned files, checkpoints): the twin
// of io/yaml_node.hpp with the same vocabulary. A value with its dotted key path and the file name, so that
// every error is one line "FILE: key: what" (InputError, exit status 2); input is quoted safely in messages.
//
//   const JsonNode top(ReadJsonFile(path), "", path);
//   top.CheckFormat("t3fls/1");
//   const std::vector<double> c = top.Get("inputs").Element(0).Get("centres").Numbers();
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "t3tune/core/input_error.hpp"

namespace t3tune {

class JsonNode {
 public:
  // `value` and `source` must outlive the node (they are referenced, not copied).
  JsonNode(const nlohmann::json& value, std::string path, const std::string& source)
      : value_(&value), path_(std::move(path)), source_(&source) {}

  const nlohmann::json& value() const { return *value_; }
  const std::string& path() const { return path_; }
  const std::string& source() const { return *source_; }

  [[noreturn]] void Fail(const std::string& what) const;
  // A failure about the (possibly absent) member `key` of this object.
  [[noreturn]] void FailKey(const std::string& key, const std::string& what) const;
  // A short, printable rendering of a value for messages.
  static std::string Brief(const nlohmann::json& v);

  // Objects.
  bool Has(const std::string& key) const;
  JsonNode Get(const std::string& key) const;  // missing -> "key: missing"
  // Every key of the object is one of `allowed`.
  void CheckKeys(const std::set<std::string>& allowed) const;
  // "format" is one of the `accepted` strings, returned (a file of another format or version is refused,
  // naming what was expected and what was found).
  std::string CheckFormat(const std::vector<std::string>& accepted) const;
  // Arrays.
  size_t Size() const;  // refuses a non-array
  JsonNode Element(size_t i) const;
  std::vector<double> Numbers() const;  // an array of finite numbers
  // null reads as NaN: JSON has no NaN or infinity, and nlohmann writes them as null (checkpoints keep them).
  double NumberOrNaN() const;
  std::vector<double> NumbersOrNaN() const;

  // Scalars.
  std::string String() const;
  bool Bool() const;
  double Number() const;  // finite
  double Positive() const;
  long Integer(long lo, long hi) const;
  template <typename E>
  E Enum(bool (*parse)(const std::string&, E*), const std::string& choices) const {
    E e{};
    if (!value_->is_string() || !parse(value_->get<std::string>(), &e)) {
      Fail("expected one of " + choices + ", got " + Brief(*value_));
    }
    return e;
  }

 private:
  std::vector<double> Array(double (JsonNode::*element)() const) const;  // an array read element by element
  std::string ChildPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const nlohmann::json* value_;
  std::string path_;
  const std::string* source_;
};

}  // namespace t3tune
