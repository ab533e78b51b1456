// Identification log reader (ParseIdentLog, docs/formats.md#log-csv): the text overload ReadIdentLog uses.
#include "fuzz_support.hpp"
#include "t3tune/ident/ident_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace t3tune;
  fuzz::ExpectInputErrorOnly("log_csv", [&] {
    const IdentLog log = ParseIdentLog(fuzz::Text(data, size), "log.csv");
    for (const IdentSegment& s : log.segments) {
      if (s.begin < 0 || s.end > static_cast<int>(log.NumRows()) || s.NumRows() <= 0) {
        fuzz::Finding("log_csv", "a segment outside the log's rows");
      }
    }
  });
  return 0;
}
