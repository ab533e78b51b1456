// Model selection by k-fold cross-validation on contiguous time blocks of a log: which FLS type, MF count
// per input, regularisation weight and method predict held-out stretches of the log best.
//
//   SelectionOptions o;                 // t1,t2,t3 x 2,3,4,5 MFs x 1e-8,1e-4,1e-2 x equation, 5 folds
//   o.base.inputs = {"z1", "z2", "z3"};
//   SelectionResult r = SelectModel(data, o);       // throws InputError for bad input, before any fit
//   WriteModelFile("model.json", r.model);          // the chosen candidate refitted on the whole log
//   WriteTextFileAtomic("candidates.csv", r.TableCsv());
//
// Folds. The samples are cut into blocks of o.base.split.block_seconds (block b = floor((t - t_0) / block)),
// the blocks are shuffled with o.seed and dealt to the folds in turn; fold f's fit trains on every other
// fold and is scored on fold f (RMSE of the FLS against the target y over fold f's samples). Blocks, not
// samples: neighbouring samples are correlated (the differentiator's window spans several), a shuffled
// sample split would score interpolation between training neighbours.
// Candidates. Every (type, MFs, regularisation, method); regularisation lambda sets the smoothing,
// interaction and shape weights of FlsRegularisation to lambda (tie and ridge as in o.base). One nested fit
// (T1 -> T2 -> T3, identify.hpp) per (MFs, regularisation, method, fold) scores all its types at once; its
// stages keep their start only when the fit is worse on training (the held-out fold never decides
// anything inside a fold's fit). Budget: o.max_fits caps the Levenberg-Marquardt fits (per fold: one per
// stage, two for a T3 stage, which also fits from the grid);
// the groups are run in increasing order of parameter count and a group that would exceed the budget is
// skipped whole (its candidates are reported as not evaluated).
// Choice: SelectionOptions::rule (default the lowest mean RMSE; the one-standard-error rule chose worse on
// the synthetic robots, docs/identification.md). The chosen candidate is then
// refitted on the whole log with o.base (its split: validation blocks for the keep-the-better rule).
// Threads: OpenMP over (group, fold) fits, each fit single-threaded, started largest group first; results
// are stored by index, so the table and the model are the same bytes for any thread count (the seconds
// column differs).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "t3tune/fuzzy/fls_model.hpp"
#include "t3tune/ident/ident_data.hpp"
#include "t3tune/ident/identify.hpp"

namespace t3tune {

struct SelectionCandidate {
  FlsType type = FlsType::kT1;
  int mfs = 3;  // per input
  double regularisation = 1e-8;
  IdentMethod method = IdentMethod::kEquationError;
  ConsequentOrder consequents = ConsequentOrder::kConstant;
  std::string Name() const;  // e.g. "t2 3mf reg=0.0001 equation" (" first-order" appended for those)
};

// What one (group, fold) fit gives the table: per stage of its nested chain (t1, t2, t3 up to the group's
// richest type), the RMSE against y on the held-out fold that the table takes (the fit's, or its start's when
// the stage kept its start) and the stage's wall time [s].
struct SelectionFoldFit {
  std::vector<double> held_out_rmse;
  std::vector<double> seconds;
};

// One (group, fold) fit: the group's richest candidate (its nested chain fits every type up to group.type),
// the held-out fold, and the number of stages of that chain (the size of SelectionFoldFit's vectors).
struct SelectionFitKey {
  SelectionCandidate group;
  int fold = 0;
  int num_stages = 0;
};

// Where a selection keeps its finished (group, fold) fits, so that a killed one continues where it was
// (`identify --select --resume` keeps them in a file; the file is the front end's business). SelectModel asks
// Load for every (group, fold) it would fit, serially, before any fit, and fits only those not returned;
// it calls Store after each fit it completes (not after a failed or cancelled one), one call at a time
// (serialised across its threads). An exception from either is rethrown by SelectModel (Store's after the
// running fits end). Since each fit is a pure function of the log, the options and its key, a selection
// that takes some fits from Load gives the same table and model as one that fits them all.
class SelectionProgress {
 public:
  virtual ~SelectionProgress() = default;
  virtual bool Load(const SelectionFitKey& key, SelectionFoldFit* fit) = 0;
  virtual void Store(const SelectionFitKey& key, const SelectionFoldFit& fit) = 0;
};

// How the table picks its candidate. kLowestMean: the lowest mean RMSE over the folds (ties: fewer
// parameters). kOneStandardError: the candidate with the fewest parameters whose mean is within one
// standard error of the lowest mean (ties: the lower mean), the standard error being the sample standard
// deviation of the best candidate's fold RMSEs over sqrt(folds) (with repeats: of all its folds' RMSEs, still
// over sqrt(folds): the repeats re-deal the same samples, they are not independent data).
enum class SelectionRule { kLowestMean, kOneStandardError };
const char* SelectionRuleToString(SelectionRule rule);

struct SelectionOptions {
  IdentifyOptions base;  // inputs, differentiator, split, iterations, ... of every fit
  std::vector<FlsType> types = {FlsType::kT1, FlsType::kT2, FlsType::kT3};
  std::vector<int> mfs = {2, 3, 4, 5};
  std::vector<double> regularisations = {1e-8, 1e-4, 1e-2};
  std::vector<IdentMethod> methods = {IdentMethod::kEquationError};
  // Consequent orders tried (a grid dimension like the method; the table gets a consequents column when
  // first-order is among them).
  std::vector<ConsequentOrder> consequents = {ConsequentOrder::kConstant};
  int folds = 5;            // >= 2
  // Repeated cross-validation: the blocks are dealt to the folds `repeats` times (shuffle seeds seed,
  // seed + 1, ...), every candidate is scored on all repeats x folds held-out folds.
  int repeats = 1;          // >= 1
  std::uint64_t seed = 1;   // block shuffle of the first repeat
  SelectionRule rule = SelectionRule::kLowestMean;
  long max_fits = 0;        // budget in Levenberg-Marquardt fits; 0: no limit
  int num_threads = 1;
  // Run the (group, fold) fits largest group first (false: in the table's order of parameter count, the
  // benchmark's baseline). Either way the same bytes; only the wall time with several threads differs.
  bool largest_first = true;
  SelectionProgress* progress = nullptr;  // not owned; null: every fit is run
  bool IsValid(std::string* why) const;
};

struct CandidateResult {
  SelectionCandidate candidate;
  int num_parameters = 0;
  bool evaluated = false;           // false: skipped by the budget
  std::vector<double> fold_rmse;    // RMSE vs y on each held-out fold (repeat-major: repeat r's fold f at r * folds + f)
  double mean_rmse = 0.0, std_rmse = 0.0;  // over the folds (std: sample standard deviation)
  double seconds = 0.0;             // wall time of its stage over all folds
};

struct SelectionResult {
  std::vector<CandidateResult> candidates;
  int chosen = -1;                  // index into candidates
  std::vector<int> fold_of_block;   // fold of each block in the first repeat (block = floor((t - t_0) / block_seconds))
  long fits = 0;                    // Levenberg-Marquardt fits run
  IdentifyOptions chosen_options;   // o.base with the chosen candidate's settings
  FlsModel model;                   // the chosen candidate refitted on the whole log
  IdentifySummary summary;          // of that fit
  double seconds = 0.0;

  // type,mfs,regularisation,method,parameters,evaluated,mean_rmse,std_rmse,fold_1..fold_k,chosen,seconds
  std::string TableCsv() const;
  nlohmann::json ToJson() const;
  std::string BriefReport() const;
};

// The samples of each fold: fold_of_sample[k] in [0, folds). Throws InputError (one line naming
// data.source) when the log has fewer blocks than folds, or when a fold has no excitation (a model input
// constant over the fold's samples, or the target constant).
std::vector<int> AssignFolds(const IdentData& data, const SelectionOptions& options, std::vector<int>* fold_of_block);

// The index of the candidate `rule` picks among the evaluated ones with a finite mean, or -1 when none.
int ChooseCandidate(const std::vector<CandidateResult>& candidates, SelectionRule rule, int folds);

// Throws InputError for invalid options or data (checked before any fit).
SelectionResult SelectModel(const IdentData& data, const SelectionOptions& options);

// o.base with the candidate's type, MF count, regularisation and method.
IdentifyOptions CandidateOptions(const IdentifyOptions& base, const SelectionCandidate& candidate);

}  // namespace t3tune
