#include "workflows/model_plots.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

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

// An input's axis label with its unit (docs/definitions.md#units); unknown names get none.
std::string AxisLabel(const std::string& name) {
  static const std::vector<std::pair<std::string, std::string>> units = {
      {"t", "s"},    {"z1", "m"}, {"z2", "1"}, {"z3", "m"},     {"e1", "m"},          {"e2", "1"},
      {"e3", "m"},   {"u1", "m/s"}, {"u2", "1/s"}, {"sigma1", "m"}, {"sigma1_dot", "m/s"}};
  for (const auto& [n, unit] : units) {
    if (n == name) return name + " [" + unit + "]";
  }
  return name;
}

}  // namespace

void PlotModelMembership(const FlsModel& model, const std::string& png_path) {
  // One panel per input with every MF's footprint at level a = 1 (upper solid, lower dashed, one colour per
  // MF, cycling through the palette; the MFs are numbered in the title instead of a 10-entry legend), and for
  // a T3 model the nested footprints of the middle MF of the first input at each level.
  std::vector<FigurePanel> panels;
  const FlsLayout layout(model);
  const int palette = static_cast<int>(kFigurePalette.size()) - 1;  // black is kept for the a = 1 footprint
  for (const FlsInput& in : model.inputs) {
    const auto [mn, mx] = std::minmax_element(in.centres.begin(), in.centres.end());
    const double span = std::max(*mx - *mn, 1e-9);
    const double lo = *mn - 0.1 * span, hi = *mx + 0.1 * span;
    FigurePanel p{"input " + in.name + ": " + std::to_string(in.NumMfs()) +
                      " MFs, left to right; upper (width wu, solid) and lower (width wl, dashed) at a = 1",
                  AxisLabel(in.name), "membership [1]", {}};
    p.legend = false;
    p.y_range = std::make_pair(-0.05, 1.08);
    p.x_range = std::make_pair(lo, hi);
    for (int j = 0; j < in.NumMfs(); ++j) {
      const std::string tag = "MF" + std::to_string(j + 1);
      const int colour = j % palette + 1;
      p.series.push_back(Curve(tag + " upper", lo, hi, in.centres[j], in.upper_widths[j], 1.0, true, colour));
      if (model.type != FlsType::kT1) {
        p.series.push_back(Curve(tag + " lower", lo, hi, in.centres[j], in.lower_widths[j], 1.0, false, colour));
      }
    }
    panels.push_back(std::move(p));
  }
  if (model.type == FlsType::kT3 && !model.inputs.empty()) {
    const FlsInput& in = model.inputs[0];
    const int j = in.NumMfs() / 2;
    const double c = in.centres[j], wu = in.upper_widths[j], wl = in.lower_widths[j];
    FigurePanel p{"input " + in.name + ", MF" + std::to_string(j + 1) +
                      ": nested footprints at each level a (U solid, L dashed)",
                  AxisLabel(in.name), "membership [1]", {}};
    p.y_range = std::make_pair(-0.05, 1.08);
    for (size_t q = 0; q < layout.levels.size(); ++q) {
      const double a = layout.levels[q];
      const int colour = static_cast<int>(q) % palette + 1;
      p.series.push_back(Curve("U, a=" + Fmt(a), c - 1.1 * wu, c + 1.1 * wu, c, wu, a, true, colour));
      p.series.push_back(Curve("L, a=" + Fmt(a), c - 1.1 * wu, c + 1.1 * wu, c, wl, a, false, colour));
    }
    panels.push_back(std::move(p));
  }
  WritePngFigure(png_path, panels, 1, 1000, 320);
}

}  // namespace t3tune
