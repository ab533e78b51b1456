// Points reader of `t3tune eval` (ParseCsv, the text overload ReadCsv uses). An accepted table must
// round-trip through FormatCsv (what eval writes) to the same names and the same bits.
#include <cstring>

#include "fuzz_support.hpp"
#include "t3tune/core/csv_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace t3tune;
  fuzz::ExpectInputErrorOnly("points_csv", [&] {
    const CsvTable table = ParseCsv(fuzz::Text(data, size), "points.csv");
    const CsvTable again = ParseCsv(FormatCsv(table), "written.csv");
    bool same = again.names == table.names && again.columns.size() == table.columns.size();
    for (size_t c = 0; same && c < table.columns.size(); ++c) {
      const std::vector<double>& a = table.columns[c];
      const std::vector<double>& b = again.columns[c];
      same = a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
    }
    if (!same) fuzz::Finding("points_csv", "an accepted table does not round-trip through FormatCsv");
  });
  return 0;
}
