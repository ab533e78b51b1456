#include "workflows/figure.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/quote.hpp"

extern char** environ;

namespace t3tune {
namespace {

// Runs `gnuplot` with `script` on stdin; returns its exit status (or -1 when it cannot start).
// Runs gnuplot on `script`; its messages go to `log_path` when given (else to our stderr).
int RunGnuplot(const std::string& script, const std::string& log_path = "") {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  if (!log_path.empty()) {
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  }
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  char arg0[] = "gnuplot";
  char* argv[] = {arg0, nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[0]);
  if (rc != 0) {
    close(fds[1]);
    return -1;
  }
  size_t done = 0;
  while (done < script.size()) {
    const ssize_t n = write(fds[1], script.data() + done, script.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
  close(fds[1]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A PNG ends with its IEND chunk (length 0, "IEND", CRC AE 42 60 82): anything shorter was cut off.
bool IsCompletePng(const std::string& path) {
  static const std::string kEnd("\x00\x00\x00\x00IEND\xae\x42\x60\x82", 12);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) || std::filesystem::file_size(path, ec) < kEnd.size()) return false;
  const std::string bytes = ReadFileToString(path);
  return bytes.compare(bytes.size() - kEnd.size(), kEnd.size(), kEnd) == 0;
}

}  // namespace

std::string GnuplotQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "''";
    else if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out + "'";
}

bool GnuplotAvailable() { return RunGnuplot("exit\n") == 0; }

const std::vector<std::string> kFigurePalette = {"#0072B2", "#D55E00", "#009E73", "#E69F00",
                                                 "#CC79A7", "#56B4E9", "#000000"};

std::pair<double, double> PaddedRange(const std::vector<double>& values, bool log_scale) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (!std::isfinite(v) || (log_scale && !(v > 0.0))) continue;
    const double w = log_scale ? std::log10(v) : v;
    lo = std::min(lo, w);
    hi = std::max(hi, w);
  }
  if (!(lo <= hi)) return log_scale ? std::make_pair(0.1, 10.0) : std::make_pair(-1.0, 1.0);
  double span = hi - lo;
  if (span <= 1e-12 * std::max(1.0, std::fabs(hi))) span = log_scale ? 1.0 : std::max(1.0, std::fabs(hi));
  lo -= kFigureMargin * span;
  hi += kFigureMargin * span;
  if (log_scale) return {std::pow(10.0, lo), std::pow(10.0, hi)};
  return {lo, hi};
}

std::pair<double, double> PanelXRange(const FigurePanel& panel) {
  if (panel.x_range) return *panel.x_range;
  std::vector<double> xs;
  for (const FigureSeries& s : panel.series) xs.insert(xs.end(), s.x.begin(), s.x.end());
  // Time axes start where the data starts: no margin on x for lines, a margin for point sets.
  bool any_points = false;
  for (const FigureSeries& s : panel.series) any_points = any_points || s.points || !s.y_low.empty();
  if (any_points) return PaddedRange(xs, panel.log_x);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : xs) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo < hi)) return PaddedRange(xs, panel.log_x);
  return {lo, hi};
}

std::pair<double, double> PanelYRange(const FigurePanel& panel, std::pair<double, double> x_range) {
  if (panel.y_range) return *panel.y_range;
  std::vector<double> ys;
  for (const FigureSeries& s : panel.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (s.x[i] < x_range.first || s.x[i] > x_range.second) continue;
      ys.push_back(s.y[i]);
      if (i < s.y_low.size()) ys.push_back(s.y_low[i]);
      if (i < s.y_high.size()) ys.push_back(s.y_high[i]);
    }
  }
  return PaddedRange(ys, panel.log_y);
}

FigureSeries Decimate(const FigureSeries& s, size_t max_points) {
  if (s.x.size() <= max_points || max_points < 2) return s;
  FigureSeries out = s;
  out.x.clear();
  out.y.clear();
  out.y_low.clear();
  out.y_high.clear();
  const double step = static_cast<double>(s.x.size() - 1) / static_cast<double>(max_points - 1);
  for (size_t k = 0; k < max_points; ++k) {
    const size_t i = static_cast<size_t>(k * step + 0.5);
    out.x.push_back(s.x[i]);
    out.y.push_back(s.y[i]);
    if (i < s.y_low.size()) out.y_low.push_back(s.y_low[i]);
    if (i < s.y_high.size()) out.y_high.push_back(s.y_high[i]);
  }
  return out;
}

void WritePngFigure(const std::string& path, const std::vector<FigurePanel>& panels, int columns, int width,
                    int height_per_row) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + ".png";
  columns = std::max(1, columns);
  const int rows = std::max(1, (static_cast<int>(panels.size()) + columns - 1) / columns);
  std::string s;
  s += "set terminal pngcairo size " + std::to_string(width) + "," + std::to_string(height_per_row * rows) +
       " noenhanced font 'Sans,9'\n";
  s += "set output " + GnuplotQuote(tmp) + "\n";
  for (size_t c = 0; c < kFigurePalette.size(); ++c) {
    s += "set linetype " + std::to_string(c + 1) + " lc rgb '" + kFigurePalette[c] + "' lw 1.5\n";
  }
  s += "set linetype cycle " + std::to_string(kFigurePalette.size()) + "\n";
  int block = 0;
  for (const FigurePanel& p : panels) {
    for (const FigureSeries& ser : p.series) {
      const bool bars = !ser.y_low.empty() && ser.y_low.size() == ser.y.size() && ser.y_high.size() == ser.y.size();
      s += "$d" + std::to_string(block++) + " << EOD\n";
      for (size_t i = 0; i < ser.x.size() && i < ser.y.size(); ++i) {
        s += FormatDouble(ser.x[i]) + " " + FormatDouble(ser.y[i]);
        if (bars) s += " " + FormatDouble(ser.y_low[i]) + " " + FormatDouble(ser.y_high[i]);
        s += "\n";
      }
      s += "EOD\n";
    }
  }
  s += "set multiplot layout " + std::to_string(rows) + "," + std::to_string(columns) + "\n";
  // Fixed margins, so the panels of a grid line up whether or not they have a legend; the legend sits in the
  // bottom margin, under the axis label, never over the data.
  bool any_legend = false;
  for (const FigurePanel& p : panels) any_legend = any_legend || p.legend;
  s += "set grid\nset key outside bottom center horizontal maxrows 2 width -3 samplen 2\nset tics out nomirror\n"
       "set border 3\nset lmargin 13\nset rmargin 4\nset bmargin " + std::string(any_legend ? "6.5" : "4") + "\n";
  block = 0;
  for (const FigurePanel& p : panels) {
    const std::pair<double, double> xr = PanelXRange(p);
    const std::pair<double, double> yr = PanelYRange(p, xr);
    s += "set title " + GnuplotQuote(p.title) + "\n";
    s += "set xlabel " + GnuplotQuote(p.x_label) + "\n";
    s += "set ylabel " + GnuplotQuote(p.y_label) + "\n";
    s += p.log_y ? "set logscale y\n" : "unset logscale y\n";
    s += p.log_x ? "set logscale x\n" : "unset logscale x\n";
    s += "set xrange [" + FormatDouble(xr.first) + ":" + FormatDouble(xr.second) + "]\n";
    s += "set yrange [" + FormatDouble(yr.first) + ":" + FormatDouble(yr.second) + "]\n";
    s += p.legend ? "set key\n" : "unset key\n";
    s += "plot ";
    size_t drawn = 0;
    for (const FigureSeries& ser : p.series) {
      const std::string data = "$d" + std::to_string(block++);
      if (ser.x.empty()) continue;
      const bool bars = !ser.y_low.empty() && ser.y_low.size() == ser.y.size() && ser.y_high.size() == ser.y.size();
      const std::string colour = ser.colour > 0 ? " lt " + std::to_string(ser.colour) : "";
      std::string style;
      if (bars) {
        style = " using 1:2:3:4 with yerrorbars pt " + std::to_string(ser.point_type) + " ps 1.0 lw " +
                FormatDouble(ser.line_width);
      } else if (ser.points) {
        style = " using 1:2 with points pt " + std::to_string(ser.point_type) + " ps 0.8";
      } else {
        style = " using 1:2 with lines lw " + FormatDouble(ser.line_width) + (ser.dashed ? " dt 2" : "");
      }
      s += (drawn++ ? ", " : "") + data + style + colour + " title " + GnuplotQuote(ser.title);
    }
    if (drawn == 0) s += "NaN notitle";
    s += "\n";
  }
  s += "unset multiplot\nset output\n";
  const std::string log = tmp + ".log";
  const int rc = RunGnuplot(s, log);
  std::string said;
  {
    std::error_code ec;
    if (fs::exists(log, ec)) said = ReadFileToString(log);
    std::remove(log.c_str());
  }
  if (rc != 0 || !IsCompletePng(tmp)) {
    std::remove(tmp.c_str());
    // A full disk shows as a short PNG and no message (gnuplot may even exit 0): with less room left than a
    // figure takes (1 MiB is above any of ours), name that reason rather than gnuplot.
    struct statvfs vfs {};
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    constexpr unsigned long long kFigureBytes = 1ull << 20;
    if (said.empty() && ::statvfs(dir.c_str(), &vfs) == 0 &&
        static_cast<unsigned long long>(vfs.f_bavail) * vfs.f_frsize < kFigureBytes) {
      throw InputError(path + ": write failed: " + std::strerror(ENOSPC));
    }
    const std::string first_line = said.substr(0, said.find('\n'));
    if (rc != 0 && said.empty()) {
      throw InputError(path + ": gnuplot failed (exit " + std::to_string(rc) +
                       "); is gnuplot installed? (.ci/setup installs gnuplot-nox)");
    }
    throw InputError(path + ": gnuplot did not write the figure" +
                     (first_line.empty() ? std::string() : ": " + QuoteForMessage(first_line, 200)));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot rename into place");
  }
}

}  // namespace t3tune
