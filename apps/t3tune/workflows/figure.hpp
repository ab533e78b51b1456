// PNG figures drawn by gnuplot (Debian's gnuplot-nox), driven without a shell: the program is started with
// an argument vector and the whole script, data included as inline datablocks, goes to its standard input.
// Titles and labels are quoted for gnuplot, so no user string is ever interpreted as a command.
//
//   FigurePanel p{"tracking errors", "t [s]", "e", {{"e1", t, e1}, {"e2", t, e2}}};
//   WritePngFigure("runs/errors.png", {p});     // panels stacked vertically; written atomically
#pragma once

#include <string>
#include <vector>

namespace t3tune {

struct FigureSeries {
  std::string title;
  std::vector<double> x, y;
  bool points = false;  // markers instead of a line
  bool dashed = false;
  int colour = 0;       // 1-based gnuplot line colour index; 0: next in the cycle
  std::vector<double> y_error{};  // non-empty: +- y_error[i] error bars (one per point)
};

struct FigurePanel {
  std::string title, x_label, y_label;
  std::vector<FigureSeries> series;
  bool log_y = false;
  bool log_x = false;
};

// Throws InputError when gnuplot is missing or fails; the PNG appears only when complete.
void WritePngFigure(const std::string& path, const std::vector<FigurePanel>& panels, int width = 900,
                    int height_per_panel = 260);

// Thin out a long series for plotting (keeps first and last points).
FigureSeries Decimate(const FigureSeries& s, size_t max_points);

// gnuplot single-quoted string literal of `text` ('' escapes a quote; control characters dropped).
std::string GnuplotQuote(const std::string& text);

bool GnuplotAvailable();

}  // namespace t3tune
