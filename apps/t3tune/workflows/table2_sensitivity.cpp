#include "workflows/table2_sensitivity.hpp"

#include <cctype>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>

#include "t3tune/core/input_error.hpp"
#include "t3tune/dynamics/builtin_plant.hpp"

namespace t3tune {
namespace {

// One cell: how it changes the options, and which plant its log (and its rollouts) run on.
struct CellChange {
  const char* name;
  std::function<void(Table2Options*)> change;
  bool mild_plant = false;
};

PlantPtr MildPlant() {
  ChainedPlant p;
  p.function = PlantFunction::kMild;
  return std::make_shared<BuiltinPlant>(p);
}

std::vector<CellChange> Changes() {
  auto mfs = [](int n) { return [n](Table2Options* o) { o->identify.mfs = {n}; }; };
  auto ts = [](double v) {
    return [v](Table2Options* o) {
      o->scenario.ts = v;
      o->controller.ts = v;
    };
  };
  auto e0 = [](double k) {
    return [k](Table2Options* o) {
      for (double& e : o->scenario.initial_error) e *= k;
    };
  };
  return {{"base", [](Table2Options*) {}},
          {"3 x 3 MFs", mfs(3)},
          {"7 x 7 MFs", mfs(7)},
          {"Ts = 5 ms", ts(5e-3)},
          {"Ts = 10 ms", ts(1e-2)},
          {"e(0) x 0.5", e0(0.5)},
          {"e(0) x 2", e0(2.0)},
          {"plant mild", [](Table2Options* o) { o->scenario.plant = MildPlant(); }, true}};
}

}  // namespace

Table2Options Table2SensitivityOptions::ReducedBudget() {
  Table2Options o;
  o.seeds = 10;
  o.process_intensities = {0.0, 1e-2};
  o.measurement_intensities = {1e-6};
  o.gains = {Table2Gains::kCommon};
  return o;
}

std::vector<std::string> Table2SensitivityCellNames() {
  std::vector<std::string> names;
  for (const CellChange& c : Changes()) names.push_back(c.name);
  return names;
}

bool Table2SensitivityOptions::IsValid(std::string* why) const {
  if (!base.IsValid(why)) return false;
  for (Table2Gains g : base.gains) {
    // Tuned gains would re-tune the spec's own scenarios, not the cell's: not a sensitivity of that cell.
    if (g != Table2Gains::kCommon) return (*why = "the Table 2 sensitivity runs common gains only"), false;
  }
  if (base.types != std::vector<FlsType>{FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
    return (*why = "the Table 2 sensitivity compares the types T1, T2, T3 in this order"), false;
  }
  if (!(significance > 0.0 && significance < 1.0)) return (*why = "significance must lie in (0, 1)"), false;
  const std::vector<std::string> known = Table2SensitivityCellNames();
  for (const std::string& c : cells) {
    bool found = false;
    for (const std::string& k : known) found = found || k == c;
    if (!found) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "'" : ", '") + k + "'";
      return (*why = "unknown sensitivity cell '" + c + "'; expected one of " + list), false;
    }
  }
  return true;
}

std::string Table2RankingClaim(const Table2Cell& earlier, const Table2Cell& later, double significance) {
  auto name = [](FlsType t) {
    std::string n = FlsTypeToString(t);  // "t1" -> "T1"
    for (char& ch : n) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return n;
  };
  const std::string a = name(later.type), b = name(earlier.type);
  if (!later.compared || !(later.estimation_test.p_value < significance)) return a + " ~ " + b;
  return a + (later.estimation.summary.mean < earlier.estimation.summary.mean ? " < " : " > ") + b;
}

Table2Sensitivity RunTable2Sensitivity(const Table2SensitivityOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  const auto start = std::chrono::steady_clock::now();
  Table2Sensitivity r;
  r.significance = o.significance;
  std::map<bool, IdentLog> logs;  // by "mild plant": every other cell shares the case study's log
  for (const CellChange& c : Changes()) {
    bool wanted = o.cells.empty();
    for (const std::string& n : o.cells) wanted = wanted || n == c.name;
    if (!wanted) continue;
    Table2Options cell = o.base;
    c.change(&cell);
    if (!cell.IsValid(&why)) throw InputError(std::string("sensitivity cell '") + c.name + "': " + why);
    if (logs.count(c.mild_plant) == 0) {
      const CsvTable csv = ClosedLoopIdentLog(o.log_seed, c.mild_plant ? MildPlant() : CaseStudyPlant());
      logs.emplace(c.mild_plant, ParseIdentLog(FormatCsv(csv), c.mild_plant ? "closed-loop log, plant mild"
                                                                            : "closed-loop log"));
    }
    r.cells.push_back({c.name, RunTable2Experiment(logs.at(c.mild_plant), cell)});
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

const Table2SensitivityCell* Table2Sensitivity::Find(const std::string& name) const {
  for (const Table2SensitivityCell& c : cells) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

std::string Table2Sensitivity::FormatTable() const {
  std::string s = "| cell | noise | estimation RMSE: T1 | T2 | T3 | p T2 vs T1 | p T3 vs T2 | ranking | tracking RMSE T1 / T2 / T3 |\n"
                  "|---|---|---|---|---|---|---|---|---|\n";
  char line[512];
  for (const Table2SensitivityCell& cell : cells) {
    const std::vector<Table2Cell>& cs = cell.result.cells;
    for (size_t i = 0; i + 2 < cs.size(); i += 3) {
      const Table2Cell &t1 = cs[i], &t2 = cs[i + 1], &t3 = cs[i + 2];
      std::snprintf(line, sizeof line,
                    "| %s | %s %.3g | %.4f +- %.4f | %.4f +- %.4f | %.4f +- %.4f | %.2g | %.2g | %s; %s | "
                    "%.3f / %.3f / %.3f |\n",
                    cell.name.c_str(), t1.kind == NoiseKind::kProcess ? "q" : "r", t1.intensity,
                    t1.estimation.summary.mean, t1.estimation.summary.half_width, t2.estimation.summary.mean,
                    t2.estimation.summary.half_width, t3.estimation.summary.mean, t3.estimation.summary.half_width,
                    t2.estimation_test.p_value, t3.estimation_test.p_value,
                    Table2RankingClaim(t1, t2, significance).c_str(), Table2RankingClaim(t2, t3, significance).c_str(),
                    t1.tracking.summary.mean, t2.tracking.summary.mean, t3.tracking.summary.mean);
      s += line;
    }
  }
  return s;
}

nlohmann::json Table2Sensitivity::ToJson() const {
  nlohmann::json j;
  j["significance"] = significance;
  j["wall_seconds"] = wall_seconds;
  j["cells"] = nlohmann::json::array();
  for (const Table2SensitivityCell& c : cells) j["cells"].push_back({{"name", c.name}, {"table2", c.result.ToJson()}});
  return j;
}

}  // namespace t3tune
