#include "workflows/figure.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"

extern char** environ;

namespace t3tune {
namespace {

// Runs `gnuplot` with `script` on stdin; returns its exit status (or -1 when it cannot start).
int RunGnuplot(const std::string& script) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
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

FigureSeries Decimate(const FigureSeries& s, size_t max_points) {
  if (s.x.size() <= max_points || max_points < 2) return s;
  FigureSeries out{s.title, {}, {}, s.points};
  const double step = static_cast<double>(s.x.size() - 1) / static_cast<double>(max_points - 1);
  for (size_t k = 0; k < max_points; ++k) {
    const size_t i = static_cast<size_t>(k * step + 0.5);
    out.x.push_back(s.x[i]);
    out.y.push_back(s.y[i]);
  }
  return out;
}

void WritePngFigure(const std::string& path, const std::vector<FigurePanel>& panels, int width,
                    int height_per_panel) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + ".png";
  std::string s;
  s += "set terminal pngcairo size " + std::to_string(width) + "," +
       std::to_string(height_per_panel * static_cast<int>(panels.size())) + " noenhanced font 'Sans,9'\n";
  s += "set output " + GnuplotQuote(tmp) + "\n";
  int block = 0;
  for (const FigurePanel& p : panels) {
    for (const FigureSeries& ser : p.series) {
      s += "$d" + std::to_string(block++) + " << EOD\n";
      for (size_t i = 0; i < ser.x.size() && i < ser.y.size(); ++i) {
        s += FormatDouble(ser.x[i]) + " " + FormatDouble(ser.y[i]);
        if (!ser.y_error.empty()) s += " " + FormatDouble(i < ser.y_error.size() ? ser.y_error[i] : 0.0);
        s += "\n";
      }
      s += "EOD\n";
    }
  }
  s += "set multiplot layout " + std::to_string(panels.size()) + ",1\n";
  s += "set grid\nset key outside right\n";
  block = 0;
  for (const FigurePanel& p : panels) {
    s += "set title " + GnuplotQuote(p.title) + "\n";
    s += "set xlabel " + GnuplotQuote(p.x_label) + "\n";
    s += "set ylabel " + GnuplotQuote(p.y_label) + "\n";
    s += p.log_y ? "set logscale y\n" : "unset logscale y\n";
    s += p.log_x ? "set logscale x\nset format x '%.0e'\n" : "unset logscale x\nset format x '% h'\n";
    s += "plot ";
    for (size_t k = 0; k < p.series.size(); ++k) {
      const FigureSeries& ser = p.series[k];
      const std::string style = !ser.y_error.empty() ? "yerrorlines lw 1.5 pt 7 ps 0.5"
                                : ser.points         ? "points pt 7 ps 0.6"
                                                     : "lines lw 1.5";
      s += (k ? ", " : "") + std::string("$d") + std::to_string(block++) +
           (ser.y_error.empty() ? " using 1:2 with " : " using 1:2:3 with ") + style + (ser.dashed ? " dt 2" : "") +
           (ser.colour > 0 ? " lc " + std::to_string(ser.colour) : "") + " title " + GnuplotQuote(ser.title);
    }
    if (p.series.empty()) s += "NaN notitle";
    s += "\n";
  }
  s += "unset multiplot\nset output\n";
  const int rc = RunGnuplot(s);
  if (rc != 0) {
    std::remove(tmp.c_str());
    throw InputError(path + ": gnuplot failed (exit " + std::to_string(rc) +
                     "); is gnuplot installed? (.ci/setup installs gnuplot-nox)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot rename into place");
  }
}

}  // namespace t3tune
