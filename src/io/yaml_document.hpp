// Loading a YAML document for the config and spec readers (private to the library: yaml-cpp is not part of
// the public interface). Beyond yaml-cpp's own syntax checks (which bound the nesting depth), the document is
// refused when a mapping key is not a plain scalar, a key appears twice in one mapping (yaml-cpp keeps the
// first silently), a scalar is not valid UTF-8 (it would break the JSON outputs later), or anchors expand to
// more than kMaxYamlNodes nodes.
#pragma once

#include <cstddef>
#include <string>

#include <yaml-cpp/yaml.h>

namespace t3tune {

constexpr std::size_t kMaxYamlNodes = 1000000;

// Throws InputError("SOURCE:LINE: ...") naming the offending key, quoted with QuoteForMessage.
YAML::Node LoadYamlDocument(const std::string& text, const std::string& source);

}  // namespace t3tune
