#include "t3tune/core/json_file.hpp"

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"

namespace t3tune {

namespace {

// Thrown from the parser callback to stop at the first container beyond the depth bound.
struct TooDeep {};

}  // namespace

nlohmann::json ReadJsonFile(const std::string& path) { return ParseJsonText(ReadFileToString(path), path); }

nlohmann::json ParseJsonText(const std::string& text, const std::string& path) {
  // nlohmann parses iteratively, but copying, comparing and dumping a document recurse once per level: a
  // deeply nested file would overflow the stack later. Every format the program reads nests a few levels.
  const auto bound_depth = [](int depth, nlohmann::json::parse_event_t event, nlohmann::json&) {
    const bool opens = event == nlohmann::json::parse_event_t::object_start ||
                       event == nlohmann::json::parse_event_t::array_start;
    if (opens && depth >= kMaxJsonDepth) throw TooDeep{};
    return true;
  };
  try {
    return nlohmann::json::parse(text, bound_depth);
  } catch (const TooDeep&) {
    throw InputError(path + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels; refused");
  } catch (const nlohmann::json::parse_error& e) {
    long line = 1;
    for (size_t i = 0; i < e.byte && i < text.size(); ++i) line += text[i] == '\n';
    throw InputError::AtLine(path, line, "not valid JSON (byte " + std::to_string(e.byte) + ")");
  } catch (const nlohmann::json::out_of_range& e) {  // e.g. 1e999: parsed, but not a double
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    throw InputError(path + ": number out of range (" + what + ")");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

void WriteJsonFileAtomic(const std::string& path, const nlohmann::json& j) { WriteFileAtomic(path, j.dump(2) + "\n"); }

}  // namespace t3tune
