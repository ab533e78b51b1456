// Identification of a T1/T2/T3 FLS model of F + d from a log (docs/formats.md#log-csv), fitted with Ceres.
//
//   IdentLog log = ReadIdentLog("robot.csv");
//   IdentifyOptions o;                      // T1, inputs z1,z2,z3, 3 MFs each, equation error
//   o.inputs = {"z1", "z2", "z3", "t"};
//   o.mfs = {3, 4, 3, 4};
//   std::string why;
//   if (!o.IsValid(&why)) ...;
//   IdentifySummary summary;
//   FlsModel model = Identify(log, o, &summary);      // throws InputError for bad input
//   std::cout << summary.BriefReport() << "\n";       // Ceres' brief report, RMSEs, time
//   WriteModelFile("model.json", model);
//
// Steps: (1) samples and the target y = z3' - z2*u1 (ident_data.hpp); (2) initial guess: evenly spaced
// centres over each input's training range, widths upper_width_factor / lower_width_factor times the
// spacing, consequents by regularised linear least squares (y is linear in them); (3) Levenberg-Marquardt
// (Ceres) over centres, widths and consequents with exact derivatives (IdentDerivatives):
//   equation error  r_i = FLS(x_i) - y_i                          (EquationErrorCost)
//   output error    z3 simulated over short windows vs measured   (OutputErrorCost, one state per window)
// plus the regularisation of fls_regularisation.hpp; (4) RMSEs on the train and validation blocks against
// y and, when the log has F_true, against the truth.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include <ceres/solver.h>
#include <nlohmann/json.hpp>

#include "t3tune/core/cancel.hpp"
#include "t3tune/core/enum_names.hpp"
#include "t3tune/fuzzy/fls_model.hpp"
#include "t3tune/ident/fls_regularisation.hpp"
#include "t3tune/ident/ident_data.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/ident/smoothing_differentiator.hpp"

namespace t3tune {

enum class IdentMethod { kEquationError, kOutputError };
inline constexpr EnumName<IdentMethod> kIdentMethodNames[] = {
    {IdentMethod::kEquationError, "equation"}, {IdentMethod::kOutputError, "output"}};
T3TUNE_ENUM_FUNCTIONS(IdentMethod, kIdentMethodNames)

enum class RobustLoss { kNone, kHuber, kCauchy, kSoftL1 };
inline constexpr EnumName<RobustLoss> kRobustLossNames[] = {
    {RobustLoss::kNone, "none"}, {RobustLoss::kHuber, "huber"}, {RobustLoss::kCauchy, "cauchy"},
    {RobustLoss::kSoftL1, "soft_l1"}};
T3TUNE_ENUM_FUNCTIONS(RobustLoss, kRobustLossNames)

// How the Jacobian is computed. The consequent columns of equation error are the exact regressor in every
// mode but kNumeric (y is linear in them). The shape columns of equation error (joint and projected):
// - kAnalytic: the hand-derived chain rule of FlsShapeGradient (fls_shape_gradient.hpp), the default;
// - kAutomatic: ceres::Jet through the parameterisation and the evaluator, seeded on the MFs each sample
//   touches (the same numbers, ~5x more time per Jacobian row);
// - kNumeric: Ceres' forward differences of the same residuals (DynamicNumericDiffCostFunction), a
//   cross-check and benchmark baseline.
// Output error uses Jets (seeded on what a window touches plus its state) for kAnalytic and kAutomatic.
enum class IdentDerivatives { kAnalytic, kAutomatic, kNumeric };
inline constexpr EnumName<IdentDerivatives> kIdentDerivativesNames[] = {
    {IdentDerivatives::kAnalytic, "analytic"}, {IdentDerivatives::kAutomatic, "automatic"},
    {IdentDerivatives::kNumeric, "numeric"}};
T3TUNE_ENUM_FUNCTIONS(IdentDerivatives, kIdentDerivativesNames)

struct IdentifyOptions {
  // T1 and 3 MFs: what cross-validated selection picks on most of the logs measured (docs/identification.md).
  FlsType type = FlsType::kT1;
  std::vector<std::string> inputs = {"z1", "z2", "z3"};  // log column names (t allowed, F_true not)
  std::vector<int> mfs = {3};        // MFs per input: one entry for all inputs, or one per input; each >= 2
  std::vector<FlsSlice> slices;      // empty: the default slices of the type (docs/definitions.md)
  // Rule consequents: constants, or first order (linear in the inputs; n + 1 numbers per rule and side).
  ConsequentOrder consequents = ConsequentOrder::kConstant;
  OutputReading output_reading = OutputReading::kOwnLevel;  // the T3 output reading (docs/evaluator.md)
  IdentMethod method = IdentMethod::kEquationError;
  IdentFrame frame = IdentFrame::kPlant;  // what is fitted (ident_data.hpp); kError needs the equation error
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale = 1.0;           // in units of y (> 0)
  IdentDerivatives derivatives = IdentDerivatives::kAnalytic;
  int num_threads = 1;
  int max_iterations = 100;
  double max_solver_seconds = 600.0;
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-10;
  // Equation error without a robust loss: project the consequents out (variable_projection_cost.hpp) and
  // let Ceres search only the MF shapes; otherwise (or when false) the joint problem over all parameters.
  bool variable_projection = true;
  bool fit_shape = true;             // false: MFs stay at the initial grid, only consequents are fitted
  // T2 and T3: fit the simpler types first and start from them (T1 -> T2 -> T3, see FitIdentData).
  bool nested = true;
  double nested_lower_ratio = 0.9;
  // A stage returns its start when its fit is worse on training, and also (when true) when it is worse on
  // the validation samples. Cross-validation sets false, so a held-out fold never decides anything.
  bool keep_start_on_validation = true;
  // Baselines reported beside the fit (baseline_models.hpp): a ridge polynomial of this total degree in the
  // inputs (-1: none) and the mean predictor.
  // Identify(log, ...): choose differentiator.half_window_steps from the data (ChooseDifferentiatorWindow,
  // ident_data.hpp) instead of using the given one.
  bool choose_half_window = false;
  int baseline_degree = 3;
  double baseline_ridge = 1e-6;  // nested T2: wl / wu at the start of the fit (in (0, 1))
  double upper_width_factor = 1.5;   // initial wu / centre spacing (> 0)
  double lower_width_factor = 1.0;   // initial wl / centre spacing, T2/T3 (0 < . <= upper_width_factor)
  FlsRegularisation regularisation;
  SmoothingDifferentiatorOptions differentiator;
  IdentSplitOptions split;
  int window_samples = 10;           // output error: samples per shooting window (>= 3)
  int substeps = 1;                  // output error: RK4 steps per sampling interval (>= 1)
  int samples_per_block = 128;       // equation error: samples per Ceres residual block (>= 1)
  bool progress = false;             // Ceres per-iteration lines on stdout
  // Set by the caller to stop: polled per Ceres iteration, stage, fold and bootstrap model; the call then
  // throws Cancelled (core/cancel.hpp). Null: never.
  const std::atomic<bool>* cancel = nullptr;

  bool IsValid(std::string* why) const;
  std::vector<int> MfsPerInput() const;  // mfs expanded to one entry per input
};

struct IdentifySummary {
  ceres::Solver::Summary solver;
  FlsType type = FlsType::kT3;
  IdentMethod method = IdentMethod::kEquationError;
  IdentDerivatives derivatives = IdentDerivatives::kAnalytic;
  bool variable_projection = false;  // whether the fit used it
  std::string source;
  std::vector<std::string> inputs;
  std::vector<int> mfs;
  int num_samples = 0, num_train = 0, num_validation = 0, num_segments = 0, num_windows = 0;
  int num_parameters = 0;
  bool has_truth = false;
  // RMSE of the FLS against the target y (train / validation), and against F_true when present (NaN if not).
  double initial_train_rmse = 0.0, initial_validation_rmse = 0.0, initial_validation_truth_rmse = 0.0;
  double train_rmse = 0.0, validation_rmse = 0.0;
  double train_truth_rmse = 0.0, validation_truth_rmse = 0.0;
  // z3 simulated over windows of window_samples started at the smoothed measurement, vs the measured z3,
  // on the validation runs (the output-error view of the same model; comparable across methods).
  double validation_z3_rmse = 0.0;
  long long zero_denominators = 0;  // evaluator events over the final RMSE evaluation
  // One entry per Levenberg-Marquardt fit (nested: t1, t2, t3 in order). A stage returns its start instead
  // of its fit when the fit is worse on the training or on the validation samples (kept_start).
  // What the keep-the-better rule compares: RMSE of the FLS against y (equation error) or of z3 over the
  // shooting windows against the measured z3 (output error), on the training and the validation samples.
  struct Criterion {
    double train = 0.0, validation = 0.0;
    bool has_validation = false;
  };
  struct Stage {
    FlsType type = FlsType::kT1;
    std::string start;  // "grid" (least-squares initial guess) or "t1 fit" / "t2 fit" (nested)
    // Where the fit started: `start`, or "grid" when a nested T3 fitted from the grid did no worse.
    std::string fitted_from;
    Criterion initial, fitted;
    double initial_train_rmse = 0.0, initial_validation_rmse = 0.0;
    double fitted_train_rmse = 0.0, fitted_validation_rmse = 0.0;
    bool kept_start = false;
    double seconds = 0.0;
  };
  std::vector<Stage> stages;
  bool nested = false;
  bool kept_initial_guess = false;  // the last stage returned its start
  // Baselines on the same samples (RMSE vs y; vs F_true when present, else NaN).
  struct Baseline {
    std::string name;  // "mean", "polynomial degree 3 (35 terms)"
    int num_parameters = 0;
    double train_rmse = 0.0, validation_rmse = 0.0, validation_truth_rmse = 0.0;
  };
  std::vector<Baseline> baselines;
  double half_window_steps = 0.0;            // the differentiator's half-window used
  DifferentiatorWindowChoice window_choice;  // when chosen from the data (empty candidates otherwise)
  double prepare_seconds = 0.0, initial_guess_seconds = 0.0, solve_seconds = 0.0, total_seconds = 0.0;

  std::string BriefReport() const;  // a few lines
  std::string FullReport() const;   // everything, including Ceres' full report
  nlohmann::json ToJson() const;
};

// The settings docs/identification.md documents for trajectory logs of the case study (inputs z1, z2, z3, t;
// 2x5x2x8 MFs; interaction and shape priors 1e-2; initial widths 1.0 / 0.6 of the spacing; 30 iterations;
// 2 threads): what the Table 2 test and `t3tune run` use.
IdentifyOptions CaseStudyIdentifyOptions(FlsType type);

// Throws InputError when the options are invalid or the inputs do not fit the log.
FlsModel Identify(const IdentLog& log, const IdentifyOptions& options, IdentifySummary* summary);
// Steps (2)-(4) on prepared samples. With options.nested (the default) a T2 is fitted from the fitted T1
// embedded as a T2 (wl = wu, wlow = wbar: the same output), a T3 from the fitted T2 embedded as a T3 with
// all slices at level (1, 1) (the same output), refitted at its own slice levels. Every stage returns the
// better of its fit and its start (no worse on training and on validation), so on the training samples
// RMSE(T3) <= RMSE(T2) <= RMSE(T1), and the returned model is never worse on the validation samples than
// the start of its last stage (summary->initial_*).
FlsModel FitIdentData(const IdentData& data, const IdentifyOptions& options, IdentifySummary* summary);

// RMSE of the model against the clean truth (F_true) over every sample of `data`; throws
// std::invalid_argument when the data has no truth column.
double TruthRmse(const FlsModel& model, const IdentData& data);
// RMSE of the model against the target y (the differentiated measured z3) over every sample of `data`.
double TargetRmse(const FlsModel& model, const IdentData& data);

}  // namespace t3tune
