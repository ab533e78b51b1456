// Figures of an FLS model's membership functions (paper Figs. 3-5): per input, every MF's upper and lower
// membership at level a = 1 (the interval footprint), and for the middle MF of the first input the nested
// footprints at every slice level (the type-3 picture).
#pragma once

#include <string>

#include "t3tune/fuzzy/fls_model.hpp"

namespace t3tune {

void PlotModelMembership(const FlsModel& model, const std::string& png_path);

}  // namespace t3tune
