#include "t3tune/tune/tune_algorithm.hpp"

#include <cctype>

namespace t3tune {
bool StringToTuneAlgorithm(const std::string& name, TuneAlgorithm* algorithm) {
  std::string key;
  for (char c : name) {
    if (c != '-' && c != '_') key += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return ValueOf(kTuneAlgorithmNames, key, algorithm);
}

bool IsGlobalAlgorithm(TuneAlgorithm algorithm) {
  switch (algorithm) {
    case TuneAlgorithm::kCrs2:
    case TuneAlgorithm::kIsres:
    case TuneAlgorithm::kDirect:
    case TuneAlgorithm::kEsch: return true;
    default: return false;
  }
}

std::string TuneAlgorithmNames() { return NamesOf(kTuneAlgorithmNames); }

}  // namespace t3tune
