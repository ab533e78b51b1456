#include "workflows/run_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "workflows/figure.hpp"

#include <cstdio>

namespace t3tune {
namespace {

constexpr size_t kMaxPoints = 1500;
constexpr double kZoomSeconds = 1.0;  // the transient panel: t in [0, 1 s]

// What one trajectory column is called on an axis, with its unit (docs/formats.md#trajectory-csv).
struct Quantity {
  std::string column, label;
};

std::string Fmt(double v, const char* format = "%.3g") {
  char buf[32];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

// The samples with t in [t0, t1], decimated: a zoom keeps full resolution over its own window.
FigureSeries Window(const LabelledTable& run, const std::string& y, const std::string& title, double t0, double t1) {
  const std::vector<double>& t = run.table.Column("t", run.source);
  const std::vector<double>& v = run.table.Column(y, run.source);
  FigureSeries s{title, {}, {}};
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t0 || t[k] > t1) continue;
    s.x.push_back(t[k]);
    s.y.push_back(v[k]);
  }
  return Decimate(s, kMaxPoints);
}

double EndTime(const std::vector<LabelledTable>& runs) {
  double end = 0.0;
  for (const LabelledTable& r : runs) {
    const std::vector<double>& t = r.table.Column("t", r.source);
    if (!t.empty()) end = std::max(end, t.back());
  }
  return end;
}

// A row of two panels: the whole run and its first second. When the transient dwarfs the rest (its range
// more than 3x that after the first second), the whole-run panel's y range is that of t >= 1 s, so the
// behaviour after the transient stays readable; the zoom shows the transient in full.
std::vector<FigurePanel> FullAndZoom(const std::vector<LabelledTable>& runs, const std::vector<Quantity>& qs,
                                     const std::string& title, const std::string& y_label) {
  const double end = EndTime(runs);
  FigurePanel full{title, "t [s]", y_label, {}}, zoom{title + ", first " + Fmt(kZoomSeconds) + " s", "t [s]", y_label, {}};
  // In plot order: the first series thick and solid at the bottom, each later one thinner and dashed on top
  // of it, so where two coincide both stay visible.
  for (size_t r = 0; r < runs.size(); ++r) {
    for (size_t k = 0; k < qs.size(); ++k) {
      const LabelledTable& run = runs[r];
      const Quantity& q = qs[k];
      const std::string name = runs.size() > 1 ? run.label + ": " + q.label : q.label;
      FigureSeries f = Window(run, q.column, name, 0.0, end), z = Window(run, q.column, name, 0.0, kZoomSeconds);
      const int index = static_cast<int>(r * qs.size() + k);
      f.colour = z.colour = index + 1;
      f.dashed = z.dashed = index > 0;
      f.line_width = z.line_width = index == 0 ? 2.5 : 1.2;
      full.series.push_back(f);
      zoom.series.push_back(z);
    }
  }
  full.x_range = std::make_pair(0.0, end);
  zoom.x_range = std::make_pair(0.0, std::min(kZoomSeconds, end));
  if (end > kZoomSeconds) {
    FigurePanel after = full;
    after.x_range = std::make_pair(kZoomSeconds, end);
    const auto whole = PanelYRange(full, *full.x_range), late = PanelYRange(after, *after.x_range);
    if (whole.second - whole.first > 3.0 * (late.second - late.first)) {
      full.y_range = late;
      full.title += " (y: range of t >= " + Fmt(kZoomSeconds) + " s)";
    }
  }
  zoom.legend = false;  // the same series as its left neighbour
  return {full, zoom};
}

void Append(std::vector<FigurePanel>* panels, const std::vector<FigurePanel>& more) {
  panels->insert(panels->end(), more.begin(), more.end());
}

}  // namespace

std::vector<std::string> PlotTrajectories(const std::vector<LabelledTable>& runs, const std::string& out_dir) {
  std::vector<std::string> written;
  if (runs.empty()) return written;
  const auto figure = [&](const std::string& name, const std::vector<FigurePanel>& panels) {
    WritePngFigure(out_dir + "/" + name, panels, 2);
    written.push_back(out_dir + "/" + name);
  };
  std::vector<FigurePanel> p;
  Append(&p, FullAndZoom(runs, {{"e1", "e1"}}, "(a) e1 = z1 - z1d", "e1 [m]"));
  Append(&p, FullAndZoom(runs, {{"e2", "e2"}}, "(b) e2 = z2 - z2d", "e2 [1]"));
  Append(&p, FullAndZoom(runs, {{"e3", "e3"}}, "(c) e3 = z3 - z3d", "e3 [m]"));
  figure("errors.png", p);

  p.clear();
  Append(&p, FullAndZoom(runs, {{"u1", "u1"}}, "(a) input u1", "u1 [m/s]"));
  Append(&p, FullAndZoom(runs, {{"u2", "u2"}}, "(b) input u2", "u2 [1/s]"));
  Append(&p, FullAndZoom(runs, {{"u1_op", "u1_op [m/s]"}, {"u2_op", "u2_op [1/s]"}},
                         "(c) optimal part u_op", "u_op [m/s], [1/s]"));
  figure("inputs.png", p);

  p.clear();
  Append(&p, FullAndZoom(runs, {{"sigma1", "sigma1"}}, "(a) sigma1 = c1 e1 + c2 e2 + c3 e3",
                         "sigma1 [m]"));
  Append(&p, FullAndZoom(runs, {{"sigma2", "sigma2"}}, "(b) sigma2 = sigma1' + sig(sigma1)^0.6",
                         "sigma2 [m/s]"));
  Append(&p, FullAndZoom(runs, {{"sigma3", "sigma3"}}, "(c) sigma3 = sigma2' + sig(sigma2)^0.6",
                         "sigma3 [m/s^2]"));
  figure("sliding.png", p);

  // One row per run (each run has its own truth); the truth thick underneath, the estimate thin on top,
  // and a last row with the difference, where a perfect estimate would hide nothing.
  p.clear();
  for (const LabelledTable& run : runs) {
    const std::string prefix = runs.size() > 1 ? run.label + ": " : "";
    std::vector<FigurePanel> row = FullAndZoom({run}, {{"F_true", "truth Delta = F(z) - F(zd) + d"}, {"Fhat", "FLS estimate Fhat"}},
                                               prefix + "estimate and truth", "Delta [m/s]");
    for (FigurePanel& panel : row) {
      // The truth first, thick, under the estimate (thin, on top): where they agree both stay visible.
      panel.series[0].line_width = 4.0;
      panel.series[0].colour = 6;  // sky blue, under
      panel.series[0].dashed = false;
      panel.series[1].line_width = 1.2;
      panel.series[1].colour = 2;  // vermillion, on top
      panel.series[1].dashed = false;
    }
    Append(&p, row);
  }
  {
    std::vector<LabelledTable> errors = runs;
    for (LabelledTable& e : errors) {
      const std::vector<double>& fhat = e.table.Column("Fhat", e.source);
      const std::vector<double>& truth = e.table.Column("F_true", e.source);
      std::vector<double> diff(fhat.size());
      for (size_t k = 0; k < fhat.size(); ++k) diff[k] = fhat[k] - truth[k];
      e.table.AddColumn("estimation_error", diff);
    }
    Append(&p, FullAndZoom(errors, {{"estimation_error", "Fhat - Delta"}}, "estimation error", "Fhat - Delta [m/s]"));
  }
  figure("estimate.png", p);

  // The robot's path in the plane with its reference: the pose columns x, y (xd, yd) of the reference's chart
  // when the trajectory has them, else z1, z3 (= x, y in the x-chart).
  p.clear();
  const bool has_pose = !runs.empty() && runs.front().table.FindColumn("x") >= 0 && runs.front().table.FindColumn("xd") >= 0;
  const std::string x_label = has_pose ? "x [m]" : "z1 = x [m]", y_label = has_pose ? "y [m]" : "z3 = y [m]";
  FigurePanel path{"path in the plane: robot (solid) and reference (dashed)", x_label, y_label, {}};
  FigurePanel start{"path, first " + Fmt(kZoomSeconds) + " s (start: filled circle)", x_label, y_label, {}};
  int colour = 1;
  for (const LabelledTable& run : runs) {
    const std::string prefix = runs.size() > 1 ? run.label + " " : "";
    const std::vector<double>& t = run.table.Column("t", run.source);
    for (int reference = 0; reference < 2; ++reference) {
      const std::vector<double>& x = run.table.Column(has_pose ? (reference ? "xd" : "x") : (reference ? "zd1" : "z1"),
                                                      run.source);
      const std::vector<double>& y = run.table.Column(has_pose ? (reference ? "yd" : "y") : (reference ? "zd3" : "z3"),
                                                      run.source);
      FigureSeries all{prefix + (reference ? "reference" : "robot"), x, y}, early{all.title, {}, {}};
      for (size_t k = 0; k < t.size(); ++k) {
        if (t[k] > kZoomSeconds) break;
        early.x.push_back(x[k]);
        early.y.push_back(y[k]);
      }
      all = Decimate(all, kMaxPoints);
      all.colour = early.colour = reference ? 7 : colour;
      all.dashed = early.dashed = reference != 0;
      path.series.push_back(all);
      start.series.push_back(early);
      if (!early.x.empty()) {
        FigureSeries mark{"", {early.x.front()}, {early.y.front()}, true};
        mark.colour = early.colour;
        start.series.push_back(mark);
      }
    }
    ++colour;
  }
  for (FigurePanel* panel : {&path, &start}) {
    const auto xr = PaddedRange([&] {
      std::vector<double> xs;
      for (const FigureSeries& s : panel->series) xs.insert(xs.end(), s.x.begin(), s.x.end());
      return xs;
    }(), false);
    panel->x_range = xr;
  }
  start.legend = false;
  figure("path.png", {path, start});
  return written;
}

std::string PlotTuningHistory(const LabelledTable& h, const std::string& out_dir) {
  const std::vector<double>& evaluation = h.table.Column("evaluation", h.source);
  const std::vector<double>& cost = h.table.Column("cost", h.source);
  const std::vector<double>& best = h.table.Column("best_cost", h.source);
  const std::vector<double>& diverged = h.table.Column("num_diverged", h.source);
  FigureSeries finite{"candidate (all scenarios finite)", {}, {}, true}, failed{"", {}, {}, true},
      best_line{"best so far", {}, {}};
  finite.colour = 1;
  failed.colour = 2;
  failed.point_type = 2;
  best_line.colour = 7;
  std::vector<double> finite_costs;
  for (size_t k = 0; k < evaluation.size(); ++k) {
    if (diverged[k] > 0.0) continue;
    finite.x.push_back(evaluation[k]);
    finite.y.push_back(cost[k]);
    finite_costs.push_back(cost[k]);
  }
  // The best so far is drawn once it is a finite candidate's cost (before that it is the penalty).
  const double max_finite =
      finite_costs.empty() ? -1.0 : *std::max_element(finite_costs.begin(), finite_costs.end());
  for (size_t k = 0; k < evaluation.size(); ++k) {
    if (best[k] <= max_finite) {
      best_line.x.push_back(evaluation[k]);
      best_line.y.push_back(best[k]);
    }
  }
  if (!finite_costs.empty()) finite_costs.insert(finite_costs.end(), best_line.y.begin(), best_line.y.end());
  std::pair<double, double> yr = PaddedRange(finite_costs, true);
  // Candidates with a diverged scenario cost >= the divergence penalty, not a tracking cost: drawn as crosses
  // on a band above the finite costs instead of at the penalty, which would squash the finite ones.
  const double band = yr.second * 1.15;
  for (size_t k = 0; k < evaluation.size(); ++k) {
    if (diverged[k] <= 0.0) continue;
    failed.x.push_back(evaluation[k]);
    failed.y.push_back(band);
  }
  failed.title = "candidate with a diverged scenario (cost >= penalty, not a tracking cost; drawn at the top): " +
                 std::to_string(failed.x.size());
  FigurePanel p{"tuning history: cost of each candidate (log scale)", "evaluation", "cost [1]", {}, true};
  p.y_range = std::make_pair(yr.first, failed.x.empty() ? yr.second : band * 1.15);
  p.series = {finite, best_line};
  if (!failed.x.empty()) p.series.push_back(failed);
  const std::string path = out_dir + "/tuning_history.png";
  WritePngFigure(path, {p}, 1, 1000, 420);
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
                            " (mean, 95 % interval)", axis, metric == std::string("estimation_rmse") ? "estimation RMSE [m/s]"
                                                                                  : "tracking RMSE [m]",
                        {}, false, true};
      for (int k = 1; k <= 3; ++k) {
        FigureSeries ser{"T" + std::to_string(k), {}, {}};
        ser.colour = k;
        std::string ps;
        for (size_t r = 0; r < type.size(); ++r) {
          if (static_cast<int>(type[r]) != k || static_cast<int>(noise[r]) != kind || gains[r] != gains[0]) continue;
          ser.x.push_back(q[r] > 0.0 ? q[r] : smallest / 10.0);
          ser.y.push_back(mean[r]);
          ser.y_low.push_back(mean[r] - ci[r]);
          ser.y_high.push_back(mean[r] + ci[r]);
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
  WritePngFigure(path, panels, 2, 1200, 330);
  return path;
}

}  // namespace t3tune
