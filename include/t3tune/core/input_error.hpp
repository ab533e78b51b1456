// The one exception type for bad user input (a malformed file, option or value).
// Its message is a single line that names the file and the line or key; the program prints it and exits 2.
// Numerical failures (a diverged rollout) are statuses, never this exception.
#pragma once

#include <stdexcept>
#include <string>

namespace t3tune {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  // "FILE:LINE: what" or "FILE: key: what".
  static InputError AtLine(const std::string& file, long line, const std::string& what) {
    return InputError(file + ":" + std::to_string(line) + ": " + what);
  }
  static InputError AtKey(const std::string& file, const std::string& key, const std::string& what) {
    return InputError(file + ": " + key + ": " + what);
  }
};

}  // namespace t3tune
