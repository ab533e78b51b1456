#include "cli_checks.hpp"

#include <cerrno>
#include <cstdlib>
#include <thread>

#include "t3tune/core/input_error.hpp"
#include "t3tune/core/quote.hpp"

namespace t3tune::app {
namespace {

int CoreCount() {
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

}  // namespace

int ResolveThreadCount(const std::string& text) {
  const int cores = CoreCount();
  const int cap = kMaxThreadsPerCore * cores;
  const std::string range = " (0 = all " + std::to_string(cores) + " cores, at most " + std::to_string(cap) + ")";
  errno = 0;
  char* end = nullptr;
  const long n = text.empty() ? -1 : std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || !(text[0] >= '0' && text[0] <= '9') || errno == ERANGE) {
    if (!text.empty() && text[0] == '-' && end && *end == '\0') {
      throw InputError("--threads: " + QuoteForMessage(text) + " is negative; expected a whole number" + range);
    }
    throw InputError("--threads: expected a whole number" + range + ", got " + QuoteForMessage(text));
  }
  if (n > cap) {
    throw InputError("--threads: " + text + " is more than this machine runs usefully" + range);
  }
  return n == 0 ? cores : static_cast<int>(n);
}

CLI::Option* AddThreadsOption(CLI::App* cmd, int* threads, const std::string& what) {
  // A callback on the text rather than CLI11's typed conversion: the messages are ours (one line, the range
  // stated), and 0 is resolved here once for every command.
  return cmd->add_option_function<std::string>(
                "--threads", [threads](const std::string& text) { *threads = ResolveThreadCount(text); },
                what + " (0 = all cores)")
      ->type_name("N");
}

}  // namespace t3tune::app
