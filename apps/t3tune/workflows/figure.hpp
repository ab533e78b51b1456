// PNG figures drawn by gnuplot (Debian's gnuplot-nox), driven without a shell: the program is started with
// an argument vector and the whole script, data included as inline datablocks, goes to its standard input.
// Titles and labels are quoted for gnuplot, so no user string is ever interpreted as a command.
//
//   FigurePanel p{"tracking errors", "t [s]", "e1 [m]", {{"e1", t, e1}}};
//   p.x_range = {0.0, 1.0};                     // a zoom; absent: the data's range
//   WritePngFigure("runs/errors.png", {p, q}, 2);  // panels row by row, 2 per row; written atomically
//
// Every figure uses the Okabe-Ito palette (distinguishable with the common colour-vision deficiencies),
// puts the legend below the plot (never over the data) and pads the data range with a margin, so no curve
// runs along the frame.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace t3tune {

struct FigureSeries {
  std::string title;
  std::vector<double> x, y;
  bool points = false;  // markers instead of a line
  bool dashed = false;
  int colour = 0;       // 1-based index into the palette (kFigurePalette); 0: next in the cycle
  // Error bars: when both are set (same size as y), a vertical interval [y_low, y_high] at each point.
  std::vector<double> y_low{}, y_high{};
  int point_type = 7;      // gnuplot point type: 7 filled circle, 6 open circle, 2 cross, 9 filled triangle
  double line_width = 1.5;
};

struct FigurePanel {
  std::string title, x_label, y_label;
  std::vector<FigureSeries> series;
  bool log_y = false;
  bool log_x = false;
  // Axis limits; absent: the finite data range (y: inside the x range) padded by kFigureMargin.
  std::optional<std::pair<double, double>> x_range{}, y_range{};
  bool legend = true;
};

// The palette, colour-blind safe (Okabe & Ito): blue, vermillion, bluish green, orange, reddish purple,
// sky blue, black. Index 1 is the first.
extern const std::vector<std::string> kFigurePalette;
constexpr double kFigureMargin = 0.06;  // share of the data span added on each side

// The padded range of the finite values (log: of the positive ones, padded in log space); values outside
// [x_lo, x_hi] of the panel's x data are ignored for y.
std::pair<double, double> PaddedRange(const std::vector<double>& values, bool log_scale);
std::pair<double, double> PanelYRange(const FigurePanel& panel, std::pair<double, double> x_range);
std::pair<double, double> PanelXRange(const FigurePanel& panel);

// Throws InputError when gnuplot is missing or fails; the PNG appears only when complete. Panels fill the
// grid row by row, `columns` per row.
void WritePngFigure(const std::string& path, const std::vector<FigurePanel>& panels, int columns = 1,
                    int width = 1000, int height_per_row = 300);

// Thin out a long series for plotting (keeps first and last points).
FigureSeries Decimate(const FigureSeries& s, size_t max_points);

// gnuplot single-quoted string literal of `text` ('' escapes a quote; control characters dropped).
std::string GnuplotQuote(const std::string& text);

bool GnuplotAvailable();

}  // namespace t3tune
