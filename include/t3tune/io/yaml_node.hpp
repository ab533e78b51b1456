// The one checked YAML reader of the config formats (sim config, tuning and validation specs, plant and
// reference blocks): a node with its dotted key path and the file name, so that every error is one line
// "FILE:LINE: key: what" (InputError, exit status 2).
//
//   YamlNode top{root, "", path};
//   top.CheckKeys({"scenario", "controller"});
//   ForKey(top, "scenario", [&](const YamlNode& n) { double t = n.Positive(); });
//   if (top.Has("seed")) seed = top.Child("seed").Integer(0, 1000);
//
// Plant and reference factories (io/scenario_registry.hpp) read their blocks through it. Its JSON twin for the
// written formats is core/json_node.hpp.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/quote.hpp"

namespace t3tune {

struct YamlNode {
  YAML::Node node;  // a handle (cheap to copy); reached through const access only, which never inserts
  std::string path;
  const std::string& source;
  // Off for documents the program assembled itself (a tuning spec's merged members): their lines are not the
  // user's, the source then names the member.
  bool with_lines = true;

  // "FILE:LINE" where the node has a position in the user's file, else "FILE".
  std::string Where() const {
    const int line = with_lines && node.IsDefined() ? node.Mark().line : -1;
    return line >= 0 ? source + ":" + std::to_string(line + 1) : source;
  }
  [[noreturn]] void Fail(const std::string& what) const { throw InputError::AtKey(Where(), path, what); }

  void CheckKeys(const std::set<std::string>& allowed) const {
    if (!node.IsMap()) Fail("expected a mapping");
    for (const auto& kv : node) {
      const std::string key = KeyForMessage(kv.first.Scalar());  // LoadYamlDocument: keys are scalars
      if (allowed.count(key) == 0) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Sub(kv.first, ChildPath(key)).Fail("unknown key (allowed: " + list + ")");
      }
    }
  }
  bool Has(const std::string& key) const { return node.IsMap() && node[key].IsDefined(); }
  std::string ChildPath(const std::string& key) const { return path.empty() ? key : path + "." + key; }
  // The value under `key` (an undefined node when absent: reading it fails naming the key).
  YamlNode Child(const std::string& key) const { return Sub(node[key], ChildPath(key)); }
  YamlNode Element(size_t i) const { return Sub(node[i], path + "[" + std::to_string(i) + "]"); }
  YamlNode Sub(const YAML::Node& n, const std::string& sub_path) const {
    return YamlNode{n, sub_path, source, with_lines};
  }
  // A list of exactly n numbers.
  template <size_t N>
  std::array<double, N> Numbers() const {
    if (!node.IsSequence() || node.size() != N) Fail("expected a list of " + std::to_string(N) + " numbers");
    std::array<double, N> v{};
    for (size_t i = 0; i < N; ++i) v[i] = Element(i).Number();
    return v;
  }

  double Number() const {
    if (!node.IsScalar()) Fail("expected a number");
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      Fail("expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(v)) Fail("expected a finite number");
    return v;
  }
  double Positive() const {
    const double v = Number();
    if (!(v > 0.0)) Fail(FormatDouble(v) + " out of range (must be > 0)");
    return v;
  }
  double NonNegative() const {
    const double v = Number();
    if (!(v >= 0.0)) Fail(FormatDouble(v) + " out of range (must be >= 0)");
    return v;
  }
  long Integer(long lo, long hi) const {
    const double v = Number();
    if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi)) {
      Fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + node.Scalar());
    }
    return static_cast<long>(v);
  }
  std::uint64_t Seed() const {
    const double v = Number();
    if (v < 0.0 || v != std::floor(v) || v > 9.007199254740992e15) Fail("expected a non-negative integer seed");
    return static_cast<std::uint64_t>(v);
  }
  bool Bool() const {
    if (!node.IsScalar()) Fail("expected true or false");
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      Fail("expected true or false, got '" + node.Scalar() + "'");
    }
  }
  std::string String() const {
    if (!node.IsScalar()) Fail("expected a string");
    return node.Scalar();
  }
  template <typename E>
  E Enum(bool (*parse)(const std::string&, E*), const std::string& choices) const {
    E e;
    const std::string s = String();
    if (!parse(s, &e)) Fail("'" + s + "' is not one of " + choices);
    return e;
  }
};

template <typename F>
void ForKey(const YamlNode& parent, const char* key, F f) {
  if (parent.Has(key)) f(parent.Child(key));
}

}  // namespace t3tune
