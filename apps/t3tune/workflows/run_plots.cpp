#include "workflows/run_plots.hpp"

#include "workflows/figure.hpp"

#include <cstdio>

namespace t3tune {
namespace {

constexpr size_t kMaxPoints = 1500;

FigureSeries Series(const LabelledTable& run, const std::string& x, const std::string& y, const std::string& title) {
  FigureSeries s{title, run.table.Column(x, run.source), run.table.Column(y, run.source)};
  return Decimate(s, kMaxPoints);
}

std::string Title(const LabelledTable& run, const std::string& what, size_t runs) {
  return runs > 1 ? run.label + " " + what : what;
}

FigurePanel Panel(const std::vector<LabelledTable>& runs, const std::vector<std::string>& columns,
                  const std::string& title, const std::string& y_label) {
  FigurePanel p{title, "t [s]", y_label, {}};
  for (const LabelledTable& run : runs) {
    for (const std::string& c : columns) p.series.push_back(Series(run, "t", c, Title(run, c, runs.size())));
  }
  return p;
}

}  // namespace

std::vector<std::string> PlotTrajectories(const std::vector<LabelledTable>& runs, const std::string& out_dir) {
  std::vector<std::string> written;
  if (runs.empty()) return written;
  const auto figure = [&](const std::string& name, const std::vector<FigurePanel>& panels) {
    WritePngFigure(out_dir + "/" + name, panels);
    written.push_back(out_dir + "/" + name);
  };
  figure("errors.png", {Panel(runs, {"e1"}, "(a) z1e", "e1"), Panel(runs, {"e2"}, "(b) z2e", "e2"),
                        Panel(runs, {"e3"}, "(c) z3e", "e3")});
  figure("inputs.png", {Panel(runs, {"u1"}, "(a) u1", "u1"), Panel(runs, {"u2"}, "(b) u2", "u2"),
                        Panel(runs, {"u1_op", "u2_op"}, "(c) u_op", "u_op")});
  figure("sliding.png", {Panel(runs, {"sigma1"}, "(a) sigma1", "sigma1"), Panel(runs, {"sigma2"}, "(b) sigma2", "sigma2"),
                         Panel(runs, {"sigma3"}, "(c) sigma3", "sigma3")});
  figure("estimate.png", {Panel(runs, {"Fhat", "F_true"}, "FLS estimate vs truth of F(z) - F(zd) + d", "value")});
  return written;
}

std::string PlotTuningHistory(const LabelledTable& h, const std::string& out_dir) {
  FigurePanel p{"tuning history", "evaluation", "cost", {}, true};
  FigureSeries cost = Series(h, "evaluation", "cost", "cost of each candidate");
  cost.points = true;
  p.series.push_back(cost);
  p.series.push_back(Series(h, "evaluation", "best_cost", "best so far"));
  const std::string path = out_dir + "/tuning_history.png";
  WritePngFigure(path, {p});
  return path;
}

std::string PlotTable2(const LabelledTable& t, const std::string& out_dir) {
  // One panel per (noise kind, metric) for the first gains mode of the table; intensities on a log axis, the
  // intensity 0 drawn one decade below the smallest non-zero one; error bars = 95 % intervals; each series'
  // title lists the paired Wilcoxon p-values against the previous type, level by level.
  const std::vector<double>& gains = t.table.Column("gains", t.source);
  const std::vector<double>& noise = t.table.Column("noise", t.source);
  const std::vector<double>& type = t.table.Column("type", t.source);
  const std::vector<double>& q = t.table.Column("intensity", t.source);
  std::vector<FigurePanel> panels;
  for (int kind = 0; kind < 2; ++kind) {
    double smallest = 0.0;
    for (size_t r = 0; r < q.size(); ++r) {
      if (static_cast<int>(noise[r]) == kind && q[r] > 0.0 && (smallest == 0.0 || q[r] < smallest)) smallest = q[r];
    }
    if (smallest == 0.0) smallest = 1.0;
    const std::string axis = kind == 0 ? "process-noise intensity q [unit^2/s] (0 drawn at left end)"
                                       : "measurement-noise intensity r [unit^2 s] (0 drawn at left end)";
    for (const char* metric : {"estimation_rmse", "tracking_rmse"}) {
      const std::vector<double>& mean = t.table.Column(std::string(metric) + "_mean", t.source);
      const std::vector<double>& ci = t.table.Column(std::string(metric) + "_ci95", t.source);
      const std::vector<double>& pv = t.table.Column(metric == std::string("estimation_rmse") ? "estimation_p"
                                                                                                : "tracking_p", t.source);
      const std::string mode = gains.empty() || gains[0] == 0.0 ? "common gains" : "tuned gains";
      FigurePanel panel{std::string(kind == 0 ? "process noise: " : "measurement noise: ") + metric + ", " + mode +
                            " (mean, 95 % interval)", axis, "RMSE", {}, false, true};
      for (int k = 1; k <= 3; ++k) {
        FigureSeries ser{"T" + std::to_string(k), {}, {}};
        ser.colour = k;
        std::string ps;
        for (size_t r = 0; r < type.size(); ++r) {
          if (static_cast<int>(type[r]) != k || static_cast<int>(noise[r]) != kind || gains[r] != gains[0]) continue;
          ser.x.push_back(q[r] > 0.0 ? q[r] : smallest / 10.0);
          ser.y.push_back(mean[r]);
          ser.y_error.push_back(ci[r]);
          if (pv[r] >= 0.0) {
            char buf[16];
            std::snprintf(buf, sizeof(buf), "%s%.2g", ps.empty() ? "" : " ", pv[r]);
            ps += buf;
          }
        }
        if (ser.x.empty()) continue;
        if (!ps.empty()) ser.title += " (p vs T" + std::to_string(k - 1) + ": " + ps + ")";
        panel.series.push_back(ser);
      }
      if (!panel.series.empty()) panels.push_back(panel);
    }
  }
  const std::string path = out_dir + "/table2.png";
  WritePngFigure(path, panels);
  return path;
}

}  // namespace t3tune
