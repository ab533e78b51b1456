// One line of a CSV file as FormatCsv writes it, for files written row by row.
#pragma once

#include <string>
#include <vector>

namespace t3tune {

// The line (with its '\n') of column names, or of numbers in shortest round-trip form (FormatDouble).
std::string FormatCsvRow(const std::vector<std::string>& names);
std::string FormatCsvRow(const std::vector<double>& values);

}  // namespace t3tune
