#include "workflows/html_report.hpp"

#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/json_file.hpp"

namespace t3tune {
namespace {

namespace fs = std::filesystem;

// Larger CSVs (trajectories, logs, the tuning history) are linked, not shown.
constexpr size_t kMaxTableRows = 60;
constexpr size_t kMaxTableColumns = 12;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The path relative to the output directory, for links that still work when the directory is moved.
std::string Relative(const std::string& path, const std::string& out_dir) {
  const std::string rel = fs::path(path).lexically_relative(out_dir).generic_string();
  return rel.empty() || rel.rfind("..", 0) == 0 ? path : rel;
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

// Every key's unit, for the table headers (docs/formats.md).
std::string HeaderWithUnit(const std::string& column) {
  if (column.find("tracking_rmse") != std::string::npos) return column + " [m]";
  if (column.find("rmse") != std::string::npos) return column + " [m/s]";
  if (column == "variance") return column + " [(m/s)^2]";
  if (column == "type") return "type (1: T1, 2: T2, 3: T3)";
  return column;
}

std::string CsvAsTable(const CsvTable& t) {
  std::string s = "<table>\n<tr>";
  for (const std::string& n : t.names) s += "<th>" + HtmlEscape(HeaderWithUnit(n)) + "</th>";
  s += "</tr>\n";
  for (size_t r = 0; r < t.NumRows(); ++r) {
    s += "<tr>";
    for (const std::vector<double>& c : t.columns) s += "<td>" + Number(c[r]) + "</td>";
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

// The identified estimator against the truth it estimates (the identification report's RMSEs).
std::string ModelToTruthGap(const std::string& out_dir) {
  const std::string path = out_dir + "/identification/estimator_report.json";
  if (!fs::exists(path)) return "";
  const nlohmann::json j = ReadJsonFile(path);
  const nlohmann::json rmse = j.value("rmse", nlohmann::json::object());
  std::string s = "<h2 id=\"gap\">Model-to-truth gap of the identified estimator</h2>\n"
                  "<p>RMSE [m/s] of the identified T3 model of Delta = F(z) - F(zd) + d on the robot log: against "
                  "the fitted target (measured, noisy) and against the noise-free truth.</p>\n<table>\n"
                  "<tr><th>quantity</th><th>train</th><th>validation</th></tr>\n";
  const auto cell = [&](const char* key) {
    return rmse.contains(key) && rmse[key].is_number() ? Number(rmse[key].get<double>()) : std::string("-");
  };
  s += "<tr><td>against the target</td><td>" + cell("train") + "</td><td>" + cell("validation") + "</td></tr>\n";
  s += "<tr><td>against the truth</td><td>" + cell("train_truth") + "</td><td>" + cell("validation_truth") +
       "</td></tr>\n</table>\n";
  return s;
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Base64Encode(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out += kAlphabet[(v >> (6 * k)) & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0u);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += two ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string WriteHtmlReport(const std::string& out_dir, const MainJobReport& report) {
  const std::string path = out_dir + "/report.html";
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       "<title>t3tune report</title>\n<style>\n"
       "body{font-family:sans-serif;max-width:1100px;margin:1em auto;padding:0 1em;color:#111}\n"
       "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;padding:2px 8px;"
       "text-align:right}th{background:#eee}\nimg{max-width:100%;border:1px solid #ddd}\n"
       "pre{background:#f6f6f6;padding:0.5em;overflow-x:auto}\nfigure{margin:1em 0}\n</style>\n</head>\n<body>\n";
  h += "<h1>t3tune main job</h1>\n<p>The paper's case study: identification, tuning, export, simulation, the "
       "Table 2 experiment. Units: e1, e3 [m], e2 [1], u1 [m/s], u2 [1/s], estimates [m/s] (docs/definitions.md "
       "of t3tune).</p>\n";
  h += "<nav><a href=\"#summary\">summary</a> | <a href=\"#gap\">model-to-truth gap</a> | <a href=\"#tables\">"
       "tables</a> | <a href=\"#figures\">figures</a> | <a href=\"#report\">printed report</a> | "
       "<a href=\"#artefacts\">artefacts</a></nav>\n";

  h += "<h2 id=\"summary\">Summary</h2>\n<table>\n<tr><th>gains</th><th>tuning cost [1]</th>"
       "<th>tracking RMSE, case study [m]</th><th>energy [(units of u)^2 s]</th></tr>\n";
  // The tuning cost is the spec's objective on the TRUE plant; the gains were tuned on the identified model.
  h += "<tr><td>default</td><td>" + Number(report.default_cost) + "</td><td>" + Number(report.default_tracking_rmse) +
       "</td><td>" + Number(report.default_energy) + "</td></tr>\n";
  h += "<tr><td>tuned</td><td>" + Number(report.tuned_cost) + "</td><td>" + Number(report.tuned_tracking_rmse) +
       "</td><td>" + Number(report.tuned_energy) + "</td></tr>\n</table>\n";

  h += "<p>Gains tuned on the identified plant model, validated on the true plant (the spec's scenarios; "
       "gap = truth - model):</p>\n<table>\n<tr><th>gains</th><th>cost, model</th><th>cost, truth</th><th>gap</th>"
       "<th>tracking RMSE, model [m]</th><th>tracking RMSE, truth [m]</th><th>gap [m]</th></tr>\n";
  const auto side_row = [](const char* label, const MainJobSide& m, const MainJobSide& t) {
    return std::string("<tr><td>") + label + "</td><td>" + Number(m.cost) + "</td><td>" + Number(t.cost) + "</td><td>" +
           Number(t.cost - m.cost) + "</td><td>" + Number(m.tracking_rmse) + "</td><td>" + Number(t.tracking_rmse) +
           "</td><td>" + Number(t.tracking_rmse - m.tracking_rmse) + "</td></tr>\n";
  };
  h += side_row("default", report.default_model, report.default_truth);
  h += side_row("tuned on the model", report.tuned_model, report.tuned_truth);
  if (!report.ensemble.empty()) h += side_row("tuned on the ensemble", report.ensemble_model, report.ensemble_truth);
  h += "</table>\n";
  h += "<p>Guard (the tuned gains must beat the defaults on every plant the tuner never saw): " +
       HtmlEscape(report.guard.Summary()) + "</p>\n";

  h += ModelToTruthGap(out_dir);

  h += "<h2 id=\"tables\">Tables</h2>\n";
  for (const std::string& a : report.artefacts) {
    // Numeric tables only: a table with text cells (the selection's candidates) is in the artefact list.
    if (!EndsWith(a, ".csv") || !fs::exists(a) || EndsWith(a, "candidates.csv")) continue;
    const CsvTable t = ReadCsv(a);
    if (t.NumRows() > kMaxTableRows || t.names.size() > kMaxTableColumns) continue;
    h += "<h3>" + HtmlEscape(Relative(a, out_dir)) + "</h3>\n" + CsvAsTable(t);
  }

  h += "<h2 id=\"figures\">Figures</h2>\n";
  for (const std::string& a : report.artefacts) {
    if (!EndsWith(a, ".png") || !fs::exists(a)) continue;
    const std::string rel = Relative(a, out_dir);
    h += "<figure><img alt=\"" + HtmlEscape(rel) + "\" src=\"data:image/png;base64," +
         Base64Encode(ReadFileToString(a)) + "\"><figcaption>" + HtmlEscape(rel) + "</figcaption></figure>\n";
  }

  h += "<h2 id=\"report\">Printed report</h2>\n<pre>" + HtmlEscape(report.text) + "</pre>\n";

  h += "<h2 id=\"artefacts\">Artefacts</h2>\n<ul>\n";
  for (const std::string& a : report.artefacts) {
    const std::string rel = Relative(a, out_dir);
    h += "<li><a href=\"" + HtmlEscape(rel) + "\">" + HtmlEscape(rel) + "</a></li>\n";
  }
  h += "<li><a href=\"report.html\">report.html</a></li>\n</ul>\n</body>\n</html>\n";
  WriteFileAtomic(path, h);
  return path;
}

}  // namespace t3tune
