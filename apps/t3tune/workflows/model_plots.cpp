#include "workflows/model_plots.hpp"

#include <algorithm>
#include <cstdio>

#include "t3tune/fuzzy/fls_layout.hpp"
#include "t3tune/fuzzy/membership.hpp"
#include "workflows/figure.hpp"

namespace t3tune {
namespace {

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2g", v);
  return buf;
}

FigureSeries Curve(const std::string& title, double lo, double hi, double c, double w, double a, bool upper,
                   int colour) {
  FigureSeries s{title, {}, {}};
  s.colour = colour;
  s.dashed = !upper;
  const int n = 400;
  for (int k = 0; k <= n; ++k) {
    const double x = lo + (hi - lo) * k / n;
    s.x.push_back(x);
    s.y.push_back(upper ? UpperMembership(x, c, w, a) : LowerMembership(x, c, w, a));
  }
  return s;
}

}  // namespace

void PlotModelMembership(const FlsModel& model, const std::string& png_path) {
  std::vector<FigurePanel> panels;
  const FlsLayout layout(model);
  for (const FlsInput& in : model.inputs) {
    const auto [mn, mx] = std::minmax_element(in.centres.begin(), in.centres.end());
    const double span = std::max(*mx - *mn, 1e-9);
    const double lo = *mn - 0.1 * span, hi = *mx + 0.1 * span;
    FigurePanel p{"input " + in.name + ": upper (wu) and lower (wl) MFs at a = 1", in.name, "membership", {}};
    for (int j = 0; j < in.NumMfs(); ++j) {
      const std::string tag = "MF" + std::to_string(j + 1);
      p.series.push_back(Curve(tag + " upper", lo, hi, in.centres[j], in.upper_widths[j], 1.0, true, j + 1));
      if (model.type != FlsType::kT1) {
        p.series.push_back(Curve(tag + " lower", lo, hi, in.centres[j], in.lower_widths[j], 1.0, false, j + 1));
      }
    }
    panels.push_back(std::move(p));
  }
  if (model.type == FlsType::kT3 && !model.inputs.empty()) {
    const FlsInput& in = model.inputs[0];
    const int j = in.NumMfs() / 2;
    const double c = in.centres[j], wu = in.upper_widths[j], wl = in.lower_widths[j];
    FigurePanel p{"input " + in.name + ", MF" + std::to_string(j + 1) + ": nested footprints at each level a",
                  in.name, "membership", {}};
    for (size_t q = 0; q < layout.levels.size(); ++q) {
      const double a = layout.levels[q];
      const int colour = static_cast<int>(q) + 1;
      p.series.push_back(Curve("U, a=" + Fmt(a), c - 1.1 * wu, c + 1.1 * wu, c, wu, a, true, colour));
      p.series.push_back(Curve("L, a=" + Fmt(a), c - 1.1 * wu, c + 1.1 * wu, c, wl, a, false, colour));
    }
    panels.push_back(std::move(p));
  }
  WritePngFigure(png_path, panels);
}

}  // namespace t3tune
