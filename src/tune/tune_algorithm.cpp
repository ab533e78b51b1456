#include "t3tune/tune/tune_algorithm.hpp"

#include <cctype>

namespace t3tune {
namespace {

constexpr TuneAlgorithm kAll[] = {TuneAlgorithm::kBobyqa, TuneAlgorithm::kSbplx, TuneAlgorithm::kCobyla,
                                  TuneAlgorithm::kNelderMead, TuneAlgorithm::kCrs2, TuneAlgorithm::kIsres,
                                  TuneAlgorithm::kDirect, TuneAlgorithm::kEsch};

}  // namespace

const char* TuneAlgorithmToString(TuneAlgorithm algorithm) {
  switch (algorithm) {
    case TuneAlgorithm::kBobyqa: return "BOBYQA";
    case TuneAlgorithm::kSbplx: return "SBPLX";
    case TuneAlgorithm::kCobyla: return "COBYLA";
    case TuneAlgorithm::kNelderMead: return "NELDERMEAD";
    case TuneAlgorithm::kCrs2: return "CRS2";
    case TuneAlgorithm::kIsres: return "ISRES";
    case TuneAlgorithm::kDirect: return "DIRECT";
    case TuneAlgorithm::kEsch: return "ESCH";
  }
  return "UNKNOWN";
}

bool StringToTuneAlgorithm(const std::string& name, TuneAlgorithm* algorithm) {
  std::string key;
  for (char c : name) {
    if (c != '-' && c != '_') key += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  for (TuneAlgorithm a : kAll) {
    if (key == TuneAlgorithmToString(a)) {
      *algorithm = a;
      return true;
    }
  }
  return false;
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

std::string TuneAlgorithmNames() {
  std::string s;
  for (TuneAlgorithm a : kAll) s += (s.empty() ? "" : ", ") + std::string(TuneAlgorithmToString(a));
  return s;
}

}  // namespace t3tune
