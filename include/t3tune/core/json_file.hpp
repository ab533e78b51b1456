// Reading JSON documents with one-line errors that name the file and the byte of a syntax error, and a bound
// on the nesting depth.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace t3tune {

// Arrays and objects nested deeper than this are refused (InputError) while parsing.
constexpr int kMaxJsonDepth = 64;

nlohmann::json ReadJsonFile(const std::string& path);
// The same for text already in memory; `source` names it in messages ("SOURCE:LINE: not valid JSON ...").
nlohmann::json ParseJsonText(const std::string& text, const std::string& source);
// Atomic, 2-space indented, numbers in shortest round-trip form.
void WriteJsonFileAtomic(const std::string& path, const nlohmann::json& j);

}  // namespace t3tune
