#include "t3tune/io/json_file.hpp"

#include "t3tune/io/atomic_file.hpp"
#include "t3tune/io/input_error.hpp"

namespace t3tune {

nlohmann::json ReadJsonFile(const std::string& path) {
  const std::string text = ReadFileToString(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    long line = 1;
    for (size_t i = 0; i < e.byte && i < text.size(); ++i) line += text[i] == '\n';
    throw InputError::AtLine(path, line, "not valid JSON (byte " + std::to_string(e.byte) + ")");
  } catch (const nlohmann::json::exception& e) {  // e.g. a number out of the range of a double (1e999)
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

void WriteJsonFileAtomic(const std::string& path, const nlohmann::json& j) { WriteFileAtomic(path, j.dump(2) + "\n"); }

}  // namespace t3tune
