// The NLopt algorithms the tuner offers, by the names used in tuning specs and on the command line.
//
//   local, derivative-free:  BOBYQA, SBPLX, COBYLA, NELDERMEAD
//   global (need the bounds, use the seeded NLopt RNG where stochastic):  CRS2, ISRES, DIRECT, ESCH
//
// DIRECT means NLopt's locally biased DIRECT-L (NLOPT_GN_DIRECT_L), CRS2 is NLOPT_GN_CRS2_LM.
// StringToTuneAlgorithm ignores case, '-' and '_' ("nelder-mead", "Nelder_Mead", "NELDERMEAD" all work).
#pragma once

#include <string>

#include "t3tune/core/enum_names.hpp"

namespace t3tune {

enum class TuneAlgorithm { kBobyqa, kSbplx, kCobyla, kNelderMead, kCrs2, kIsres, kDirect, kEsch };

inline constexpr EnumName<TuneAlgorithm> kTuneAlgorithmNames[] = {
    {TuneAlgorithm::kBobyqa, "BOBYQA"}, {TuneAlgorithm::kSbplx, "SBPLX"}, {TuneAlgorithm::kCobyla, "COBYLA"},
    {TuneAlgorithm::kNelderMead, "NELDERMEAD"}, {TuneAlgorithm::kCrs2, "CRS2"}, {TuneAlgorithm::kIsres, "ISRES"},
    {TuneAlgorithm::kDirect, "DIRECT"}, {TuneAlgorithm::kEsch, "ESCH"}};
inline const char* TuneAlgorithmToString(TuneAlgorithm a) { return NameOf(kTuneAlgorithmNames, a); }
bool StringToTuneAlgorithm(const std::string& name, TuneAlgorithm* algorithm);
bool IsGlobalAlgorithm(TuneAlgorithm algorithm);
// "BOBYQA, SBPLX, COBYLA, NELDERMEAD, CRS2, ISRES, DIRECT, ESCH", for error messages and --help.
std::string TuneAlgorithmNames();

}  // namespace t3tune
