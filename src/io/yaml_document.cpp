#include "yaml_document.hpp"

#include <set>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "t3tune/core/input_error.hpp"
#include "t3tune/core/quote.hpp"

namespace t3tune {
namespace {

[[noreturn]] void Fail(const std::string& source, const YAML::Node& at, const std::string& what) {
  const int line = at.Mark().line;
  throw InputError(line >= 0 ? source + ":" + std::to_string(line + 1) + ": " + what : source + ": " + what);
}

bool IsUtf8(const std::string& s) {
  try {
    (void)nlohmann::json(s).dump();  // nlohmann's dump validates UTF-8 (type_error 316 otherwise)
    return true;
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
}

void CheckScalar(const std::string& source, const YAML::Node& n) {
  if (!IsUtf8(n.Scalar())) Fail(source, n, "not valid UTF-8: " + QuoteForMessage(n.Scalar()));
}

}  // namespace

YAML::Node LoadYamlDocument(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  // An explicit stack: the walk's depth is the document's, and aliases may share subtrees.
  std::vector<YAML::Node> pending{root};
  std::size_t visited = 0;
  while (!pending.empty()) {
    const YAML::Node n = pending.back();
    pending.pop_back();
    if (++visited > kMaxYamlNodes) {
      Fail(source, n, "more than " + std::to_string(kMaxYamlNodes) + " nodes (anchors expanded); refused");
    }
    if (n.IsScalar()) {
      CheckScalar(source, n);
    } else if (n.IsSequence()) {
      for (const YAML::Node& child : n) pending.push_back(child);
    } else if (n.IsMap()) {
      std::set<std::string> keys;
      for (const auto& kv : n) {
        if (!kv.first.IsScalar()) Fail(source, kv.first, "a mapping key must be a plain name, not a list or a mapping");
        CheckScalar(source, kv.first);
        if (!keys.insert(kv.first.Scalar()).second) {
          Fail(source, kv.first, "key " + QuoteForMessage(kv.first.Scalar()) + " appears twice in one mapping");
        }
        pending.push_back(kv.second);
      }
    }
  }
  return root;
}

}  // namespace t3tune
