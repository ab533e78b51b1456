#include "t3tune/ident/model_selection.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <tuple>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "ident_helpers.hpp"

namespace t3tune {
namespace {

using ident_helpers::Clock;
using ident_helpers::Fail;
using ident_helpers::Seconds;

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

int NumParameters(FlsType type, int num_inputs, int mfs, ConsequentOrder consequents) {
  const int nmf = num_inputs * mfs;
  const int terms = consequents == ConsequentOrder::kFirstOrder ? num_inputs + 1 : 1;
  const int rules = static_cast<int>(std::lround(std::pow(mfs, num_inputs))) * terms;
  return type == FlsType::kT1 ? 2 * nmf + rules : 3 * nmf + 2 * rules;
}

// The stage of a nested fit that produced `type` (T1 is stage 0, T2 stage 1, T3 stage 2).
int StageOf(FlsType type) { return static_cast<int>(type); }

// A fold's fit trains on every fold but `fold`, scored on `fold`.
IdentData FoldData(const IdentData& d, const std::vector<int>& fold_of_sample, int fold) {
  IdentData f = d;
  for (int k = 0; k < d.NumSamples(); ++k) f.validation[static_cast<size_t>(k)] = fold_of_sample[static_cast<size_t>(k)] == fold;
  // Runs lie inside one segment and one block, and folds are made of whole blocks.
  for (IdentData::Run& run : f.runs) run.validation = f.validation[static_cast<size_t>(run.begin)] != 0;
  return f;
}

// What the table takes from a fold's nested fit.
SelectionFoldFit FoldFitOf(const IdentifySummary& summary) {
  SelectionFoldFit f;
  for (const IdentifySummary::Stage& st : summary.stages) {
    f.held_out_rmse.push_back(st.kept_start ? st.initial_validation_rmse : st.fitted_validation_rmse);
    f.seconds.push_back(st.seconds);
  }
  return f;
}

}  // namespace

const char* SelectionRuleToString(SelectionRule rule) {
  return rule == SelectionRule::kLowestMean ? "lowest-mean" : "one-standard-error";
}

int ChooseCandidate(const std::vector<CandidateResult>& candidates, SelectionRule rule, int folds) {
  int best = -1;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const CandidateResult& c = candidates[i];
    if (!c.evaluated || !std::isfinite(c.mean_rmse)) continue;
    if (best < 0 || c.mean_rmse < candidates[static_cast<size_t>(best)].mean_rmse ||
        (c.mean_rmse == candidates[static_cast<size_t>(best)].mean_rmse &&
         c.num_parameters < candidates[static_cast<size_t>(best)].num_parameters)) {
      best = static_cast<int>(i);
    }
  }
  if (best < 0 || rule == SelectionRule::kLowestMean) return best;
  const CandidateResult& b = candidates[static_cast<size_t>(best)];
  const double bound = b.mean_rmse + b.std_rmse / std::sqrt(static_cast<double>(folds));
  int chosen = best;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const CandidateResult& c = candidates[i];
    if (!c.evaluated || !(c.mean_rmse <= bound)) continue;
    const CandidateResult& k = candidates[static_cast<size_t>(chosen)];
    if (c.num_parameters < k.num_parameters || (c.num_parameters == k.num_parameters && c.mean_rmse < k.mean_rmse)) {
      chosen = static_cast<int>(i);
    }
  }
  return chosen;
}

std::string SelectionCandidate::Name() const {
  return std::string(FlsTypeToString(type)) + " " + std::to_string(mfs) + "mf reg=" + Num(regularisation) + " " +
         IdentMethodToString(method) + (consequents == ConsequentOrder::kConstant ? "" : " first-order");
}

bool SelectionOptions::IsValid(std::string* why) const {
  std::string w;
  if (!base.IsValid(&w)) return Fail(why, w);
  if (types.empty() || mfs.empty() || regularisations.empty() || methods.empty() || consequents.empty()) {
    return Fail(why, "SelectionOptions: types, mfs, regularisations, methods and consequents must each list at least "
                     "one value");
  }
  for (int m : mfs) {
    if (m < 2) return Fail(why, "SelectionOptions::mfs has " + std::to_string(m) + "; each must be >= 2");
    if (std::pow(m, static_cast<double>(base.inputs.size())) > 20000) {
      return Fail(why, "SelectionOptions::mfs = " + std::to_string(m) + " gives more than 20000 rules");
    }
  }
  for (double r : regularisations) {
    if (!(r >= 0.0) || !std::isfinite(r)) {
      return Fail(why, "SelectionOptions::regularisations has " + FormatDouble(r) + "; each must be >= 0");
    }
  }
  if (folds < 2) return Fail(why, "SelectionOptions::folds = " + std::to_string(folds) + "; must be >= 2");
  if (repeats < 1) return Fail(why, "SelectionOptions::repeats = " + std::to_string(repeats) + "; must be >= 1");
  if (max_fits < 0) return Fail(why, "SelectionOptions::max_fits must be >= 0");
  if (num_threads < 1) return Fail(why, "SelectionOptions::num_threads must be >= 1");
  return true;
}

IdentifyOptions CandidateOptions(const IdentifyOptions& base, const SelectionCandidate& c) {
  IdentifyOptions o = base;
  o.type = c.type;
  o.mfs = {c.mfs};
  o.method = c.method;
  o.consequents = c.consequents;
  o.regularisation.smoothing = c.regularisation;
  o.regularisation.interaction = c.regularisation;
  o.regularisation.shape = c.regularisation;
  return o;
}

std::vector<int> AssignFolds(const IdentData& d, const SelectionOptions& o, std::vector<int>* fold_of_block) {
  if (d.NumSamples() == 0) throw InputError(d.source + ": no samples to select a model on");
  const double block = o.base.split.block_seconds;
  const double t0 = d.t.front();
  std::vector<long> block_of_sample(static_cast<size_t>(d.NumSamples()));
  std::vector<long> blocks;
  for (int k = 0; k < d.NumSamples(); ++k) {
    const long b = static_cast<long>(std::floor((d.t[static_cast<size_t>(k)] - t0) / block));
    block_of_sample[static_cast<size_t>(k)] = b;
    if (blocks.empty() || blocks.back() != b) blocks.push_back(b);
  }
  blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  if (static_cast<int>(blocks.size()) < o.folds) {
    throw InputError(d.source + ": the log has " + std::to_string(blocks.size()) + " blocks of " + FormatDouble(block) +
                     " s with samples; " + std::to_string(o.folds) +
                     " folds need at least as many (use fewer folds or shorter blocks)");
  }
  // Shuffle the blocks (std::mt19937_64 is fully specified; the swap loop is ours, not std::shuffle,
  // whose algorithm is the library's) and deal them to the folds in turn.
  std::mt19937_64 engine(o.seed);
  std::vector<size_t> order(blocks.size());
  std::iota(order.begin(), order.end(), size_t{0});
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[engine() % i]);
  std::map<long, int> fold_by_block;
  for (size_t i = 0; i < order.size(); ++i) fold_by_block[blocks[order[i]]] = static_cast<int>(i % static_cast<size_t>(o.folds));
  if (fold_of_block != nullptr) {
    fold_of_block->clear();
    for (long b : blocks) fold_of_block->push_back(fold_by_block[b]);
  }
  std::vector<int> fold(static_cast<size_t>(d.NumSamples()));
  for (int k = 0; k < d.NumSamples(); ++k) fold[static_cast<size_t>(k)] = fold_by_block[block_of_sample[static_cast<size_t>(k)]];
  // Excitation: every model input and the target must vary inside every fold.
  const int n = d.NumInputs();
  for (int f = 0; f < o.folds; ++f) {
    std::vector<double> lo(static_cast<size_t>(n + 1), std::numeric_limits<double>::infinity());
    std::vector<double> hi(static_cast<size_t>(n + 1), -std::numeric_limits<double>::infinity());
    int count = 0;
    for (int k = 0; k < d.NumSamples(); ++k) {
      if (fold[static_cast<size_t>(k)] != f) continue;
      ++count;
      for (int i = 0; i <= n; ++i) {
        const double v = i < n ? d.x[static_cast<size_t>(k * n + i)] : d.y[static_cast<size_t>(k)];
        lo[static_cast<size_t>(i)] = std::min(lo[static_cast<size_t>(i)], v);
        hi[static_cast<size_t>(i)] = std::max(hi[static_cast<size_t>(i)], v);
      }
    }
    for (int i = 0; i <= n; ++i) {
      if (!(hi[static_cast<size_t>(i)] > lo[static_cast<size_t>(i)])) {
        const std::string what = i < n ? "model input '" + d.input_names[static_cast<size_t>(i)] + "'" : "the target y";
        throw InputError(d.source + ": selection fold " + std::to_string(f + 1) + " (" + std::to_string(count) +
                         " samples) has no excitation: " + what + " is constant over it (" +
                         FormatDouble(lo[static_cast<size_t>(i)]) + ")");
      }
    }
  }
  return fold;
}

SelectionResult SelectModel(const IdentData& d, const SelectionOptions& o) {
  const Clock::time_point start = Clock::now();
  std::string why;
  if (!o.IsValid(&why)) throw InputError(d.source + ": " + why);
  if (static_cast<int>(o.base.inputs.size()) != d.NumInputs()) {
    throw InputError(d.source + ": SelectionOptions::base.inputs has " + std::to_string(o.base.inputs.size()) +
                     " names but the data has " + std::to_string(d.NumInputs()) + " inputs");
  }
  SelectionResult r;
  // Held-out folds of every repeat, repeat-major: fold_data[r * folds + f].
  std::vector<IdentData> fold_data;
  for (int rep = 0; rep < o.repeats; ++rep) {
    SelectionOptions dealt = o;
    dealt.seed = o.seed + static_cast<std::uint64_t>(rep);
    const std::vector<int> fold_of_sample = AssignFolds(d, dealt, rep == 0 ? &r.fold_of_block : nullptr);
    for (int f = 0; f < o.folds; ++f) fold_data.push_back(FoldData(d, fold_of_sample, f));
  }
  const int num_folds = static_cast<int>(fold_data.size());

  // Groups: one nested fit per (MFs, regularisation, method) up to the richest type asked for, in
  // increasing order of parameter count (then as listed).
  FlsType richest = FlsType::kT1;
  for (FlsType t : o.types) richest = std::max(richest, t);
  struct Group {
    SelectionCandidate top;  // type = richest
    int parameters = 0;
    bool run = false;
  };
  std::vector<Group> groups;
  for (int m : o.mfs) {
    for (double reg : o.regularisations) {
      for (IdentMethod method : o.methods) {
        for (ConsequentOrder order : o.consequents) {
          Group g;
          g.top = {richest, m, reg, method, order};
          g.parameters = NumParameters(richest, d.NumInputs(), m, order);
          groups.push_back(g);
        }
      }
    }
  }
  std::stable_sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) { return a.parameters < b.parameters; });
  // Stages of the nested chain, plus the T3 stage's second fit from the grid (identify.hpp).
  const long fits_per_group = static_cast<long>(num_folds) * (StageOf(richest) + 1 + (richest == FlsType::kT3 ? 1 : 0));
  for (Group& g : groups) {
    if (o.max_fits == 0 || r.fits + fits_per_group <= o.max_fits) {
      g.run = true;
      r.fits += fits_per_group;
    }
  }
  std::vector<std::pair<int, int>> tasks;  // (group, fold)
  for (size_t g = 0; g < groups.size(); ++g) {
    if (!groups[g].run) continue;
    for (int f = 0; f < num_folds; ++f) tasks.push_back({static_cast<int>(g), f});
  }
  std::vector<SelectionFoldFit> fold_fits(tasks.size());
  std::vector<std::string> errors(tasks.size());
  // Fits a progress store already holds are taken from it (SelectionProgress).
  const int num_stages = StageOf(richest) + 1;
  const auto key_of = [&](size_t i) {
    return SelectionFitKey{groups[static_cast<size_t>(tasks[i].first)].top, tasks[i].second, num_stages};
  };
  std::vector<char> loaded(tasks.size(), 0);
  for (size_t i = 0; i < tasks.size() && o.progress != nullptr; ++i) {
    loaded[i] = o.progress->Load(key_of(i), &fold_fits[i]) ? 1 : 0;
    if (loaded[i] && (fold_fits[i].held_out_rmse.size() != static_cast<size_t>(num_stages) ||
                      fold_fits[i].seconds.size() != static_cast<size_t>(num_stages))) {
      throw InputError(d.source + ": selection progress of '" + key_of(i).group.Name() + "' fold " +
                       std::to_string(tasks[i].second + 1) + " has the wrong number of stages (expected " +
                       std::to_string(num_stages) + ")");
    }
  }
  std::string store_error;
  // Started largest group first (longest-processing-time order): the threads then end together instead of
  // one thread fitting the biggest group's folds alone at the end. Results are stored by task index.
  std::vector<size_t> run_order(tasks.size());
  std::iota(run_order.begin(), run_order.end(), size_t{0});
  if (o.largest_first) {
    std::stable_sort(run_order.begin(), run_order.end(), [&](size_t a, size_t b) {
      return groups[static_cast<size_t>(tasks[a].first)].parameters > groups[static_cast<size_t>(tasks[b].first)].parameters;
    });
  }
#pragma omp parallel for schedule(dynamic, 1) num_threads(o.num_threads)
  for (long k = 0; k < static_cast<long>(tasks.size()); ++k) {
    const size_t i = run_order[static_cast<size_t>(k)];
    if (loaded[i] || IsCancelled(o.base.cancel)) continue;  // cancelled: thrown below, once the loop is done
    IdentifyOptions fit = CandidateOptions(o.base, groups[static_cast<size_t>(tasks[i].first)].top);
    fit.num_threads = 1;
    fit.nested = true;
    fit.keep_start_on_validation = false;
    try {
      IdentifySummary summary;
      FitIdentData(fold_data[static_cast<size_t>(tasks[i].second)], fit, &summary);
      fold_fits[i] = FoldFitOf(summary);
    } catch (const std::exception& e) {
      errors[i] = e.what();
      continue;
    }
    if (o.progress != nullptr && !IsCancelled(o.base.cancel)) {  // a cancelled fit may have stopped early
#pragma omp critical(t3tune_selection_progress)
      {
        try {
          if (store_error.empty()) o.progress->Store(key_of(i), fold_fits[i]);
        } catch (const std::exception& e) {
          store_error = e.what();
        }
      }
    }
  }
  ThrowIfCancelled(o.base.cancel, "identify");
  if (!store_error.empty()) throw InputError(store_error);
  for (const std::string& e : errors) {
    if (!e.empty()) throw InputError(e);  // the first in task order: the same message for any thread count
  }

  // One row per (type, MFs, regularisation, method), in the order of the options' lists.
  std::map<std::tuple<int, double, int, int>, size_t> group_index;
  for (size_t g = 0; g < groups.size(); ++g) {
    const SelectionCandidate& top = groups[g].top;
    group_index[{top.mfs, top.regularisation, static_cast<int>(top.method), static_cast<int>(top.consequents)}] = g;
  }
  for (FlsType type : o.types) {
    for (int m : o.mfs) {
      for (double reg : o.regularisations) {
        for (IdentMethod method : o.methods) {
         for (ConsequentOrder order : o.consequents) {
          CandidateResult c;
          c.candidate = {type, m, reg, method, order};
          c.num_parameters = NumParameters(type, d.NumInputs(), m, order);
          const size_t g = group_index.at({m, reg, static_cast<int>(method), static_cast<int>(order)});
          c.evaluated = groups[g].run;
          if (c.evaluated) {
            for (size_t i = 0; i < tasks.size(); ++i) {
              if (tasks[i].first != static_cast<int>(g)) continue;
              c.fold_rmse.push_back(fold_fits[i].held_out_rmse[static_cast<size_t>(StageOf(type))]);
              c.seconds += fold_fits[i].seconds[static_cast<size_t>(StageOf(type))];
            }
            double sum = 0.0;
            for (double v : c.fold_rmse) sum += v;
            c.mean_rmse = sum / static_cast<double>(c.fold_rmse.size());
            double sq = 0.0;
            for (double v : c.fold_rmse) sq += (v - c.mean_rmse) * (v - c.mean_rmse);
            c.std_rmse = std::sqrt(sq / static_cast<double>(c.fold_rmse.size() - 1));
          }
          r.candidates.push_back(c);
         }
        }
      }
    }
  }
  r.chosen = ChooseCandidate(r.candidates, o.rule, o.folds);
  if (r.chosen < 0) {
    throw InputError(d.source + ": no candidate was evaluated within the budget of " + std::to_string(o.max_fits) +
                     " fits (one candidate group needs " + std::to_string(fits_per_group) + ")");
  }
  r.chosen_options = CandidateOptions(o.base, r.candidates[static_cast<size_t>(r.chosen)].candidate);
  r.chosen_options.num_threads = o.num_threads;
  r.model = FitIdentData(d, r.chosen_options, &r.summary);
  r.seconds = Seconds(start);
  return r;
}

std::string SelectionResult::TableCsv() const {
  bool first_order = false;
  for (const CandidateResult& c : candidates) first_order = first_order || c.candidate.consequents != ConsequentOrder::kConstant;
  std::string s = std::string("type,mfs,regularisation,method,") + (first_order ? "consequents," : "") +
                  "parameters,evaluated,mean_rmse,std_rmse";
  const size_t folds = candidates.empty() ? 0 : std::max_element(candidates.begin(), candidates.end(),
                                                                 [](const CandidateResult& a, const CandidateResult& b) {
                                                                   return a.fold_rmse.size() < b.fold_rmse.size();
                                                                 })->fold_rmse.size();
  for (size_t f = 0; f < folds; ++f) s += ",fold_" + std::to_string(f + 1);
  s += ",chosen,seconds\n";
  for (size_t i = 0; i < candidates.size(); ++i) {
    const CandidateResult& c = candidates[i];
    s += std::string(FlsTypeToString(c.candidate.type)) + "," + std::to_string(c.candidate.mfs) + "," +
         FormatDouble(c.candidate.regularisation) + "," + IdentMethodToString(c.candidate.method) + "," +
         (first_order ? std::string(ConsequentOrderToString(c.candidate.consequents)) + "," : std::string()) +
         std::to_string(c.num_parameters) + "," + (c.evaluated ? "1" : "0") + ",";
    s += c.evaluated ? FormatDouble(c.mean_rmse) + "," + FormatDouble(c.std_rmse) : std::string(",");
    for (size_t f = 0; f < folds; ++f) s += "," + (f < c.fold_rmse.size() ? FormatDouble(c.fold_rmse[f]) : "");
    s += std::string(",") + (static_cast<int>(i) == chosen ? "1" : "0") + "," + Num(c.seconds) + "\n";
  }
  return s;
}

nlohmann::json SelectionResult::ToJson() const {
  nlohmann::json j;
  j["chosen"] = chosen >= 0 ? candidates[static_cast<size_t>(chosen)].candidate.Name() : "";
  j["fits"] = fits;
  j["seconds"] = seconds;
  j["fold_of_block"] = fold_of_block;
  j["candidates"] = nlohmann::json::array();
  for (const CandidateResult& c : candidates) {
    nlohmann::json row = {{"type", FlsTypeToString(c.candidate.type)},
                          {"mfs", c.candidate.mfs},
                          {"regularisation", c.candidate.regularisation},
                          {"method", IdentMethodToString(c.candidate.method)},
                          {"consequents", ConsequentOrderToString(c.candidate.consequents)},
                          {"parameters", c.num_parameters},
                          {"evaluated", c.evaluated},
                          {"seconds", c.seconds}};
    if (c.evaluated) {
      row["fold_rmse"] = c.fold_rmse;
      row["mean_rmse"] = c.mean_rmse;
      row["std_rmse"] = c.std_rmse;
    }
    j["candidates"].push_back(row);
  }
  j["final_fit"] = summary.ToJson();
  return j;
}

std::string SelectionResult::BriefReport() const {
  int evaluated = 0;
  for (const CandidateResult& c : candidates) evaluated += c.evaluated ? 1 : 0;
  std::string r = "select: " + std::to_string(evaluated) + " of " + std::to_string(candidates.size()) +
                  " candidates evaluated (" + std::to_string(fits) + " fits, " +
                  std::to_string(fold_of_block.empty() ? 0 : *std::max_element(fold_of_block.begin(), fold_of_block.end()) + 1) +
                  " folds), " + Num(seconds) + " s\n";
  if (chosen >= 0) {
    const CandidateResult& c = candidates[static_cast<size_t>(chosen)];
    r += "  chosen: " + c.candidate.Name() + ", cross-validation RMSE " + Num(c.mean_rmse) + " +- " + Num(c.std_rmse) +
         " (" + std::to_string(c.num_parameters) + " parameters)\n";
  }
  return r + summary.BriefReport();
}

}  // namespace t3tune
