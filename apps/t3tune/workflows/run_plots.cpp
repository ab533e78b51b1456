#include "workflows/run_plots.hpp"

#include "workflows/figure.hpp"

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
  const std::vector<double>& type = t.table.Column("type", t.source);
  const std::vector<double>& var = t.table.Column("variance", t.source);
  const std::vector<double>& est = t.table.Column("estimation_rmse_mean", t.source);
  const std::vector<double>& trk = t.table.Column("tracking_rmse_mean", t.source);
  const std::vector<double>& paper = t.table.Column("paper_rmse", t.source);
  FigurePanel pe{"Table 2: estimation RMSE (ours: lines; paper: points)", "noise variance", "RMSE", {}, true};
  FigurePanel pt{"tracking RMSE", "noise variance", "RMSE", {}};
  for (int k = 1; k <= 3; ++k) {
    const std::string name = "T" + std::to_string(k);
    FigureSeries e{name + " ours", {}, {}}, p{name + " paper", {}, {}, true}, tr{name, {}, {}};
    e.colour = p.colour = tr.colour = k;
    for (size_t r = 0; r < type.size(); ++r) {
      if (static_cast<int>(type[r]) != k) continue;
      e.x.push_back(var[r]);
      e.y.push_back(est[r]);
      tr.x.push_back(var[r]);
      tr.y.push_back(trk[r]);
      if (paper[r] > 0.0) {
        p.x.push_back(var[r]);
        p.y.push_back(paper[r]);
      }
    }
    if (e.x.empty()) continue;
    pe.series.push_back(e);
    if (!p.x.empty()) pe.series.push_back(p);
    pt.series.push_back(tr);
  }
  const std::string path = out_dir + "/table2.png";
  WritePngFigure(path, {pe, pt});
  return path;
}

}  // namespace t3tune
