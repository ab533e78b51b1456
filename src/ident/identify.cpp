#include "t3tune/ident/identify.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

#include <ceres/dynamic_numeric_diff_cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/ident/baseline_models.hpp"
#include "t3tune/ident/consequent_least_squares.hpp"
#include "t3tune/ident/equation_error_cost.hpp"
#include "t3tune/ident/fls_parameter_vector.hpp"
#include "t3tune/ident/linear_prior.hpp"
#include "t3tune/ident/output_error_cost.hpp"
#include "t3tune/ident/variable_projection_cost.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "ident_helpers.hpp"

namespace t3tune {
namespace {

using ident_helpers::Clock;
using ident_helpers::Fail;
using ident_helpers::Seconds;

std::unique_ptr<ceres::LossFunction> MakeLoss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::kNone: return nullptr;
    case RobustLoss::kHuber: return std::make_unique<ceres::HuberLoss>(scale);
    case RobustLoss::kCauchy: return std::make_unique<ceres::CauchyLoss>(scale);
    case RobustLoss::kSoftL1: return std::make_unique<ceres::SoftLOneLoss>(scale);
  }
  return nullptr;
}

// Shooting windows of `size` samples over [begin, end); a short remainder joins the last window.
std::vector<std::pair<int, int>> SplitWindows(int begin, int end, int size) {
  std::vector<std::pair<int, int>> w;
  for (int b = begin; b < end; b += size) w.push_back({b, std::min(end, b + size)});
  if (w.size() > 1 && w.back().second - w.back().first < 3) {
    const int last_end = w.back().second;
    w.pop_back();
    w.back().second = last_end;
  }
  if (!w.empty() && w.back().second - w.back().first < 2) w.pop_back();
  return w;
}

OutputErrorWindow MakeWindow(const IdentData& d, int begin, int end, int substeps) {
  OutputErrorWindow w;
  const size_t b = static_cast<size_t>(begin);
  w.count = end - begin;
  w.t = &d.t[b];
  w.z3 = &d.z3[b];
  w.z2 = &d.z2[b];
  w.u1 = &d.u1[b];
  for (int i = 0; i < d.NumInputs(); ++i) {
    const std::string& name = d.input_names[static_cast<size_t>(i)];
    const bool is_time = name == "t";
    w.input_is_time.push_back(is_time);
    w.inputs.push_back(is_time || name == "z3" ? nullptr : &d.columns[static_cast<size_t>(i)][b]);
  }
  w.scale = 1.0 / (d.t[static_cast<size_t>(end - 1)] - d.t[b]);
  w.substeps = substeps;
  return w;
}

struct Rmse {
  double sum = 0.0;
  long count = 0;
  void Add(double e) {
    sum += e * e;
    ++count;
  }
  double Value() const { return count > 0 ? std::sqrt(sum / static_cast<double>(count)) : std::nan(""); }
};

struct Errors {
  Rmse train, validation, train_truth, validation_truth;
  long long zero_denominators = 0;
};

// RMSE of z3 simulated over windows of the training (validation = false) or validation runs, each window
// started at the smoothed measurement, against the measured z3.
double Z3WindowRmse(const FlsParameterVector& pv, const std::vector<double>& shape, const std::vector<double>& cons,
                    const IdentData& d, const IdentifyOptions& o, bool validation) {
  Rmse r;
  std::vector<double> pred;
  for (const IdentData::Run& run : d.runs) {
    if (run.validation != validation) continue;
    for (const auto& [b, e] : SplitWindows(run.begin, run.end, o.window_samples)) {
      OutputErrorCost cost(&pv, MakeWindow(d, b, e, o.substeps), nullptr);
      pred.resize(static_cast<size_t>(e - b));
      cost.Predict(shape.data(), cons.data(), d.z3_smooth[static_cast<size_t>(b)], pred.data());
      for (int k = 1; k < e - b; ++k) r.Add(pred[static_cast<size_t>(k)] - d.z3[static_cast<size_t>(b + k)]);
    }
  }
  return r.Value();
}

double Z3WindowRmse(const FlsModel& model, const IdentData& d, const IdentifyOptions& o, bool validation) {
  FlsParameterVector pv(model);
  std::vector<double> shape(static_cast<size_t>(pv.ShapeSize())), cons(static_cast<size_t>(pv.ConsequentSize()));
  pv.FromModel(model, shape.data(), cons.data());
  return Z3WindowRmse(pv, shape, cons, d, o, validation);
}

std::string Num(double v, int digits = 4) {
  if (std::isnan(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string JoinNames(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

std::string JoinInts(const std::vector<int>& v, const char* sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + std::to_string(v[i]);
  return s;
}

// Residuals of one of our costs without derivatives, for ceres::DynamicNumericDiffCostFunction.
struct ResidualsOnly {
  std::unique_ptr<ceres::CostFunction> cost;
  bool operator()(double const* const* parameters, double* residuals) const {
    return cost->Evaluate(parameters, residuals, nullptr);
  }
};

ceres::CostFunction* WithDerivatives(ceres::CostFunction* cost, IdentDerivatives d) {
  if (d != IdentDerivatives::kNumeric) return cost;
  auto* numeric = new ceres::DynamicNumericDiffCostFunction<ResidualsOnly, ceres::FORWARD>(
      new ResidualsOnly{std::unique_ptr<ceres::CostFunction>(cost)});
  for (int size : cost->parameter_block_sizes()) numeric->AddParameterBlock(size);
  numeric->SetNumResiduals(cost->num_residuals());
  return numeric;
}

nlohmann::json NullableNumber(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

std::vector<int> IdentifyOptions::MfsPerInput() const {
  if (mfs.size() == 1) return std::vector<int>(inputs.size(), mfs[0]);
  return mfs;
}

IdentifyOptions CaseStudyIdentifyOptions(FlsType type) {
  IdentifyOptions o;
  o.type = type;
  o.inputs = {"z1", "z2", "z3", "t"};
  o.mfs = {2, 5, 2, 8};
  o.regularisation.interaction = 1e-2;
  o.regularisation.shape = 1e-2;
  o.upper_width_factor = 1.0;
  o.lower_width_factor = 0.6;
  o.max_iterations = 30;
  o.num_threads = 2;
  return o;
}

bool IdentifyOptions::IsValid(std::string* why) const {
  if (inputs.empty()) return Fail(why, "IdentifyOptions::inputs is empty; list at least one log column");
  if (frame == IdentFrame::kError && method != IdentMethod::kEquationError) {
    return Fail(why, "IdentifyOptions::frame = error needs method = equation (output error integrates z3)");
  }
  if (mfs.size() != 1 && mfs.size() != inputs.size()) {
    return Fail(why, "IdentifyOptions::mfs has " + std::to_string(mfs.size()) + " entries; expected 1 or " +
                         std::to_string(inputs.size()) + " (one per input)");
  }
  long long rules = 1;
  for (size_t i = 0; i < mfs.size(); ++i) {
    if (mfs[i] < 2) {
      return Fail(why, "IdentifyOptions::mfs[" + std::to_string(i) + "] = " + std::to_string(mfs[i]) + "; must be >= 2");
    }
    rules *= mfs.size() == 1 ? static_cast<long long>(std::pow(mfs[0], static_cast<double>(inputs.size()))) : mfs[i];
    if (rules > 20000) return Fail(why, "IdentifyOptions::mfs gives more than 20000 rules");
  }
  if (!slices.empty()) {
    FlsModel probe = FlsModel::MakeGrid(type, {"x"}, {{0.0, 1.0}}, {2});
    probe.slices = slices;
    std::string w;
    if (!probe.IsValid(&w)) return Fail(why, "IdentifyOptions::" + w);
  }
  if (!(loss_scale > 0.0) || !std::isfinite(loss_scale)) {
    return Fail(why, "IdentifyOptions::loss_scale = " + FormatDouble(loss_scale) + "; must be > 0");
  }
  if (num_threads < 1) return Fail(why, "IdentifyOptions::num_threads = " + std::to_string(num_threads) + "; must be >= 1");
  if (max_iterations < 0) {
    return Fail(why, "IdentifyOptions::max_iterations = " + std::to_string(max_iterations) + "; must be >= 0");
  }
  if (!(max_solver_seconds > 0.0)) return Fail(why, "IdentifyOptions::max_solver_seconds must be > 0");
  if (!(function_tolerance >= 0.0) || !(gradient_tolerance >= 0.0) || !(parameter_tolerance >= 0.0)) {
    return Fail(why, "IdentifyOptions: tolerances must be >= 0");
  }
  if (!(upper_width_factor > 0.0) || !std::isfinite(upper_width_factor)) {
    return Fail(why, "IdentifyOptions::upper_width_factor = " + FormatDouble(upper_width_factor) + "; must be > 0");
  }
  if (!(lower_width_factor > 0.0) || !(lower_width_factor <= upper_width_factor)) {
    return Fail(why, "IdentifyOptions::lower_width_factor = " + FormatDouble(lower_width_factor) +
                         "; must be in (0, upper_width_factor]");
  }
  std::string w;
  if (!regularisation.IsValid(&w) || !differentiator.IsValid(&w) || !split.IsValid(&w)) return Fail(why, w);
  if (!(nested_lower_ratio > 0.0) || !(nested_lower_ratio < 1.0)) {
    return Fail(why, "IdentifyOptions::nested_lower_ratio = " + FormatDouble(nested_lower_ratio) + "; must be in (0, 1)");
  }
  if (window_samples < 3) {
    return Fail(why, "IdentifyOptions::window_samples = " + std::to_string(window_samples) + "; must be >= 3");
  }
  if (substeps < 1) return Fail(why, "IdentifyOptions::substeps = " + std::to_string(substeps) + "; must be >= 1");
  if (samples_per_block < 1) return Fail(why, "IdentifyOptions::samples_per_block must be >= 1");
  if (baseline_degree < -1 || baseline_degree > 8) {
    return Fail(why, "IdentifyOptions::baseline_degree = " + std::to_string(baseline_degree) + "; must be in -1..8");
  }
  if (!(baseline_ridge >= 0.0)) return Fail(why, "IdentifyOptions::baseline_ridge must be >= 0");
  return true;
}

FlsModel Identify(const IdentLog& log, const IdentifyOptions& o, IdentifySummary* summary) {
  const Clock::time_point start = Clock::now();
  std::string why;
  if (!o.IsValid(&why)) throw InputError(log.source + ": " + why);
  IdentifyOptions used = o;
  DifferentiatorWindowChoice choice;
  if (o.choose_half_window) {
    choice = ChooseDifferentiatorWindow(log, o.differentiator.degree, {3, 4, 6, 8, 12, 16}, o.frame);
    used.differentiator.half_window_steps = choice.chosen;
  }
  const IdentData data = PrepareIdentData(log, used.inputs, used.differentiator, used.split, used.frame);
  const double prepare = Seconds(start);
  FlsModel model = FitIdentData(data, used, summary);
  summary->window_choice = choice;
  summary->prepare_seconds = prepare;
  summary->total_seconds = Seconds(start);
  return model;
}

namespace {

Errors MeasureModel(const FlsModel& model, const IdentData& d) {
  // The model itself, not its parameter vector: FromModel clips wl == wu (a T1 carried into T2) to 1 - 1e-9.
  FlsEvaluator eval(model);
  Errors e;
  const int n = d.NumInputs();
  for (int k = 0; k < d.NumSamples(); ++k) {
    const double y = eval.Evaluate(&d.x[static_cast<size_t>(k * n)]);
    const bool val = d.validation[static_cast<size_t>(k)] != 0;
    (val ? e.validation : e.train).Add(y - d.y[static_cast<size_t>(k)]);
    if (d.HasTruth()) (val ? e.validation_truth : e.train_truth).Add(y - d.truth[static_cast<size_t>(k)]);
  }
  e.zero_denominators = eval.workspace().zero_denominators;
  return e;
}

// A fitted model of `from`'s simpler type as a model of `type` with the same output on every input:
// T1 -> T2: lower widths = upper widths, lower consequents = upper ones (already stored so), one slice (1, 1);
// T2 -> T3: `num_slices` slices all at level (1, 1), whose average is the T2 output.
FlsModel Embed(const FlsModel& from, FlsType type, int num_slices) {
  FlsModel m = from;
  m.type = type;
  m.slices.assign(static_cast<size_t>(type == FlsType::kT3 ? num_slices : 1), FlsSlice{1.0, 1.0});
  return m;
}

// What a stage's keep-the-better rule compares, on the training and the validation samples: the quantity
// the method fits (equation error: the FLS against y; output error: z3 over the shooting windows against
// the measured z3, since y carries the differentiated measurement noise output error avoids).
using Criterion = IdentifySummary::Criterion;

Criterion StageCriterion(const FlsModel& model, const Errors& e, const IdentData& d, const IdentifyOptions& o) {
  Criterion c;
  c.has_validation = e.validation.count > 0;
  if (o.method == IdentMethod::kOutputError) {
    c.train = Z3WindowRmse(model, d, o, false);
    c.validation = c.has_validation ? Z3WindowRmse(model, d, o, true) : std::nan("");
  } else {
    c.train = e.train.Value();
    c.validation = e.validation.Value();
  }
  return c;
}

// True when `fit` is no worse than `start` on the training samples and (when asked and there are any) on
// the validation samples: the rule that decides which of the two a stage returns.
bool NoWorse(const Criterion& fit, const Criterion& start, bool on_validation) {
  if (!(fit.train <= start.train)) return false;
  return !on_validation || !start.has_validation || fit.validation <= start.validation;
}

// Ends the Levenberg-Marquardt iterations once the caller's cancel flag is set (the stage then throws).
class CancelCallback : public ceres::IterationCallback {
 public:
  explicit CancelCallback(const std::atomic<bool>* flag) : flag_(flag) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return IsCancelled(flag_) ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const std::atomic<bool>* flag_;
};

// One Levenberg-Marquardt fit of a model of o.type (its slices: o.slices or the type's defaults) from
// `start` (nullptr: the grid and least-squares initial guess). Returns the fit, or `start` when the fit is
// worse on the training or the validation samples (`kept_start` in the stage report).
FlsModel FitStage(const IdentData& d, const IdentifyOptions& o, const FlsModel* start, const std::string& start_name,
                  IdentifySummary* s) {
  ThrowIfCancelled(o.cancel, "identify");
  const Clock::time_point begin = Clock::now();
  const int n = d.NumInputs();
  std::vector<double> x_train, y_train;
  for (int k = 0; k < d.NumSamples(); ++k) {
    if (d.validation[static_cast<size_t>(k)]) continue;
    x_train.insert(x_train.end(), d.x.begin() + k * n, d.x.begin() + (k + 1) * n);
    y_train.push_back(d.y[static_cast<size_t>(k)]);
  }
  const int num_train = static_cast<int>(y_train.size());
  s->num_train = num_train;
  s->num_validation = d.NumSamples() - num_train;
  const int min_train = 2 * static_cast<int>(n) + 2;
  if (num_train < min_train) {
    throw InputError(d.source + ": only " + std::to_string(num_train) + " training samples; need at least " +
                     std::to_string(min_train));
  }

  // (2) Initial guess: grid over the training range, consequents by least squares; or the given start.
  std::vector<std::array<double, 2>> ranges(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int k = 0; k < num_train; ++k) {
      lo = std::min(lo, x_train[static_cast<size_t>(k * n + i)]);
      hi = std::max(hi, x_train[static_cast<size_t>(k * n + i)]);
    }
    if (!(hi > lo)) {
      throw InputError(d.source + ": model input '" + d.input_names[static_cast<size_t>(i)] +
                       "' is constant over the training samples (" + FormatDouble(lo) + "); drop it from --inputs");
    }
    ranges[static_cast<size_t>(i)] = {lo, hi};
  }
  const std::vector<int> mfs = o.MfsPerInput();
  FlsModel initial = FlsModel::MakeGrid(o.type, d.input_names, ranges, mfs, o.upper_width_factor,
                                        o.type == FlsType::kT1 ? o.upper_width_factor : o.lower_width_factor);
  if (!o.slices.empty()) initial.slices = o.slices;
  initial.output_reading = o.output_reading;
  if (o.consequents == ConsequentOrder::kFirstOrder) initial = initial.WithFirstOrderConsequents();
  FlsParameterVector pv(initial);
  std::vector<double> shape(static_cast<size_t>(pv.ShapeSize())), cons(static_cast<size_t>(pv.ConsequentSize()));
  std::vector<double> spacing;
  for (int i = 0; i < n; ++i) {
    const double h = (ranges[static_cast<size_t>(i)][1] - ranges[static_cast<size_t>(i)][0]) / (mfs[static_cast<size_t>(i)] - 1);
    spacing.insert(spacing.end(), static_cast<size_t>(mfs[static_cast<size_t>(i)]), h);
  }
  const LinearPrior cons_prior = ConsequentPrior(pv, o.regularisation, num_train);
  if (start != nullptr) {
    FlsModel restart = *start;
    restart.slices = initial.slices;  // the T3 stage fits at its own levels from the T2 solution
    // A T1 carried into T2 has wl = wu, where wl = wu * sigmoid(r) is saturated (r -> inf) and the
    // Jacobian in r vanishes: start the lower widths just inside (the start itself is kept exact below).
    const double ratio = o.nested_lower_ratio;
    for (FlsInput& in : restart.inputs) {
      for (size_t k = 0; k < in.lower_widths.size(); ++k) {
        in.lower_widths[k] = std::min(in.lower_widths[k], ratio * in.upper_widths[k]);
      }
    }
    pv.FromModel(restart, shape.data(), cons.data());
  } else {
    pv.FromModel(initial, shape.data(), cons.data());
    if (!FitConsequents(pv, shape.data(), x_train.data(), y_train.data(), num_train, cons_prior, cons.data())) {
      throw InputError(d.source + ": the initial least-squares problem is singular; raise the regularisation");
    }
  }
  const LinearPrior shape_prior = ShapePrior(pv, shape.data(), spacing, o.regularisation, num_train);
  const FlsModel start_model = start != nullptr ? *start : pv.ToModel(shape.data(), cons.data());
  const Errors initial_errors = MeasureModel(start_model, d);
  s->initial_train_rmse = initial_errors.train.Value();
  s->initial_validation_rmse = initial_errors.validation.Value();
  s->initial_validation_truth_rmse = initial_errors.validation_truth.Value();
  s->initial_guess_seconds += Seconds(begin);

  // (3) Ceres.
  const Clock::time_point solve_start = Clock::now();
  std::unique_ptr<ceres::LossFunction> loss = MakeLoss(o.loss, o.loss_scale);
  ceres::Problem problem;
  std::vector<double> states;  // output error: one z3(t_0) per window
  std::vector<std::pair<int, int>> windows;
  const bool projected = o.method == IdentMethod::kEquationError && o.loss == RobustLoss::kNone &&
                         o.variable_projection && o.fit_shape;
  s->variable_projection = projected;
  const ShapeDerivatives shape_derivatives =
      o.derivatives == IdentDerivatives::kAutomatic ? ShapeDerivatives::kJet : ShapeDerivatives::kAnalytic;
  VariableProjectionCost* projection = nullptr;
  if (projected) {
    projection = new VariableProjectionCost(&pv, x_train.data(), y_train.data(), num_train, &cons_prior, o.num_threads,
                                            shape_derivatives);
    problem.AddResidualBlock(WithDerivatives(projection, o.derivatives), nullptr, shape.data());
  } else if (o.method == IdentMethod::kEquationError) {
    for (int b = 0; b < num_train; b += o.samples_per_block) {
      const int count = std::min(o.samples_per_block, num_train - b);
      problem.AddResidualBlock(
          WithDerivatives(new EquationErrorCost(&pv, &x_train[static_cast<size_t>(b * n)],
                                                &y_train[static_cast<size_t>(b)], count, loss.get(),
                                                shape_derivatives),
                          o.derivatives),
          nullptr, shape.data(), cons.data());
    }
  } else {
    for (const IdentData::Run& run : d.runs) {
      if (run.validation) continue;
      for (const auto& w : SplitWindows(run.begin, run.end, o.window_samples)) windows.push_back(w);
    }
    if (windows.empty()) throw InputError(d.source + ": no training window of at least 2 samples for output error");
    states.resize(windows.size());
    for (size_t k = 0; k < windows.size(); ++k) {
      states[k] = d.z3_smooth[static_cast<size_t>(windows[k].first)];
      problem.AddResidualBlock(
          WithDerivatives(
              new OutputErrorCost(&pv, MakeWindow(d, windows[k].first, windows[k].second, o.substeps), loss.get()),
              o.derivatives),
          nullptr, shape.data(), cons.data(), &states[k]);
    }
  }
  s->num_windows = static_cast<int>(windows.size());
  if (!projected && !cons_prior.Empty()) {
    problem.AddResidualBlock(new LinearPriorCost(cons_prior), nullptr, cons.data());
  }
  if (!shape_prior.Empty()) problem.AddResidualBlock(new LinearPriorCost(shape_prior), nullptr, shape.data());
  if (!o.fit_shape) problem.SetParameterBlockConstant(shape.data());
  s->num_parameters = (o.fit_shape ? pv.ShapeSize() : 0) + pv.ConsequentSize();

  ceres::Solver::Options so;
  so.linear_solver_type = o.method == IdentMethod::kOutputError ? ceres::DENSE_SCHUR : ceres::DENSE_NORMAL_CHOLESKY;
  so.num_threads = o.num_threads;
  so.max_num_iterations = o.max_iterations;
  so.max_solver_time_in_seconds = o.max_solver_seconds;
  so.function_tolerance = o.function_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  so.minimizer_progress_to_stdout = o.progress;
  so.logging_type = o.progress ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  CancelCallback cancel(o.cancel);
  if (o.cancel != nullptr) so.callbacks.push_back(&cancel);
  if (o.fit_shape || o.method == IdentMethod::kOutputError) ceres::Solve(so, &problem, &s->solver);
  ThrowIfCancelled(o.cancel, "identify");
  if (projected && !projection->Consequents(shape.data(), cons.data())) {
    throw InputError(d.source + ": the least-squares problem for the consequents became singular");
  }
  s->solve_seconds += Seconds(solve_start);

  // (4) Keep the better of the fit and its start.
  FlsModel fitted = pv.ToModel(shape.data(), cons.data());
  const Errors fit_errors = MeasureModel(fitted, d);
  IdentifySummary::Stage stage;
  stage.type = o.type;
  stage.start = start_name;
  stage.fitted_from = start_name;
  stage.initial_train_rmse = initial_errors.train.Value();
  stage.initial_validation_rmse = initial_errors.validation.Value();
  stage.fitted_train_rmse = fit_errors.train.Value();
  stage.fitted_validation_rmse = fit_errors.validation.Value();
  stage.initial = StageCriterion(start_model, initial_errors, d, o);
  stage.fitted = StageCriterion(fitted, fit_errors, d, o);
  stage.kept_start = !NoWorse(stage.fitted, stage.initial, o.keep_start_on_validation);
  stage.seconds = Seconds(begin);
  s->stages.push_back(stage);
  return stage.kept_start ? start_model : fitted;
}

}  // namespace

FlsModel FitIdentData(const IdentData& d, const IdentifyOptions& o, IdentifySummary* s) {
  const Clock::time_point start = Clock::now();
  std::string why;
  if (!o.IsValid(&why)) throw InputError(d.source + ": " + why);
  if (static_cast<int>(o.inputs.size()) != d.NumInputs()) {
    throw InputError(d.source + ": IdentifyOptions::inputs has " + std::to_string(o.inputs.size()) +
                     " names but the data has " + std::to_string(d.NumInputs()) + " inputs");
  }
  *s = IdentifySummary();
  s->type = o.type;
  s->method = o.method;
  s->derivatives = o.derivatives;
  s->source = d.source;
  s->inputs = d.input_names;
  s->mfs = o.MfsPerInput();
  s->num_samples = d.NumSamples();
  s->num_segments = d.num_segments;
  s->has_truth = d.HasTruth();
  s->nested = o.nested && o.type != FlsType::kT1;
  s->half_window_steps = o.differentiator.half_window_steps;

  // Nesting: T1 from the grid, T2 from the T1 fit, T3 from the T2 fit; each stage returns a model no worse
  // than its start on the training and validation samples, so the richer type is never worse on training.
  const int num_slices = static_cast<int>(o.slices.empty() ? FlsModel::DefaultSlices(o.type).size() : o.slices.size());
  std::vector<FlsType> chain;
  if (s->nested) {
    for (FlsType t : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
      chain.push_back(t);
      if (t == o.type) break;
    }
  } else {
    chain.push_back(o.type);
  }
  FlsModel model;
  for (size_t k = 0; k < chain.size(); ++k) {
    IdentifyOptions stage = o;
    stage.type = chain[k];
    if (chain[k] != o.type) stage.slices.clear();
    FlsModel embedded;
    if (k > 0) embedded = Embed(model, chain[k], num_slices);
    model = FitStage(d, stage, k > 0 ? &embedded : nullptr,
                     k > 0 ? std::string(FlsTypeToString(chain[k - 1])) + " fit" : "grid", s);
    if (chain[k] == FlsType::kT3 && k > 0) {
      // New slice levels are not a continuation of the T2 solution (its cost is not the T2 cost), so the
      // T3 stage also fits from the grid and keeps that fit when it is no worse than the nested result.
      IdentifySummary grid = *s;
      grid.stages.clear();
      const FlsModel from_grid = FitStage(d, stage, nullptr, "grid", &grid);
      IdentifySummary::Stage& st = s->stages.back();
      const IdentifySummary::Stage& gs = grid.stages.back();
      const IdentifySummary::Criterion nested_result = st.kept_start ? st.initial : st.fitted;
      st.seconds += gs.seconds;
      if (!gs.kept_start && NoWorse(gs.fitted, nested_result, o.keep_start_on_validation)) {
        model = from_grid;
        st.fitted = gs.fitted;
        st.fitted_train_rmse = gs.fitted_train_rmse;
        st.fitted_validation_rmse = gs.fitted_validation_rmse;
        st.kept_start = false;
        st.fitted_from = "grid";
        s->solver = grid.solver;
      }
      s->solve_seconds = grid.solve_seconds;
      s->initial_guess_seconds = grid.initial_guess_seconds;
    }
  }
  // The summary's initial guess is the last stage's start (the embedded simpler fit when nested).
  const IdentifySummary::Stage& last = s->stages.back();
  s->initial_train_rmse = last.initial_train_rmse;
  s->initial_validation_rmse = last.initial_validation_rmse;
  s->kept_initial_guess = last.kept_start;

  // (5) Errors of the returned model.
  const Errors e = MeasureModel(model, d);
  s->train_rmse = e.train.Value();
  s->validation_rmse = e.validation.Value();
  s->train_truth_rmse = e.train_truth.Value();
  s->validation_truth_rmse = e.validation_truth.Value();
  s->zero_denominators = e.zero_denominators;
  // Baselines, fitted on the same training samples.
  auto baseline = [&](const std::string& name, int parameters, const auto& predict) {
    Errors b;
    for (int k = 0; k < d.NumSamples(); ++k) {
      const double y = predict(&d.x[static_cast<size_t>(k * d.NumInputs())]);
      const bool val = d.validation[static_cast<size_t>(k)] != 0;
      (val ? b.validation : b.train).Add(y - d.y[static_cast<size_t>(k)]);
      if (d.HasTruth() && val) b.validation_truth.Add(y - d.truth[static_cast<size_t>(k)]);
    }
    s->baselines.push_back({name, parameters, b.train.Value(), b.validation.Value(), b.validation_truth.Value()});
  };
  const double mean = MeanBaseline(d);
  baseline("mean", 1, [mean](const double*) { return mean; });
  if (o.baseline_degree >= 0) {
    const PolynomialBaseline poly = FitPolynomialBaseline(d, o.baseline_degree, o.baseline_ridge);
    baseline("polynomial degree " + std::to_string(o.baseline_degree) + " (" + std::to_string(poly.NumTerms()) +
                 " terms, ridge " + Num(o.baseline_ridge) + ")",
             poly.NumTerms(), [&poly](const double* x) { return poly.Evaluate(x); });
  }
  // The window simulation integrates z3' = FLS + z2*u1: meaningful only in the plant frame.
  if (o.frame == IdentFrame::kPlant) {
    FlsParameterVector pv(model);
    std::vector<double> shape(static_cast<size_t>(pv.ShapeSize())), cons(static_cast<size_t>(pv.ConsequentSize()));
    pv.FromModel(model, shape.data(), cons.data());
    s->validation_z3_rmse = Z3WindowRmse(pv, shape, cons, d, o, true);
  } else {
    s->validation_z3_rmse = std::nan("");
  }
  s->total_seconds = Seconds(start);
  return model;
}

std::string IdentifySummary::BriefReport() const {
  std::string r;
  int rules = 1;
  for (int m : mfs) rules *= m;
  r += std::string("identify: ") + FlsTypeToString(type) + " FLS on " + JoinNames(inputs) + " (" +
       JoinInts(mfs, "x") + " MFs, " + std::to_string(rules) + " rules, " + std::to_string(num_parameters) +
       " parameters), " + IdentMethodToString(method) + " error\n";
  r += "  data " + source + ": " + std::to_string(num_samples) + " samples in " + std::to_string(num_segments) +
       " segments; train " + std::to_string(num_train) + ", validation " + std::to_string(num_validation);
  if (method == IdentMethod::kOutputError) r += ", " + std::to_string(num_windows) + " shooting windows";
  if (variable_projection) r += ", consequents projected out";
  r += "\n  Ceres: " + solver.BriefReport() + "\n";
  r += "  iterations " + std::to_string(solver.iterations.empty() ? 0 : solver.iterations.size() - 1) +
       ", solve " + Num(solve_seconds, 3) + " s, total " + Num(total_seconds, 3) + " s\n";
  r += "  RMSE vs y       train " + Num(train_rmse) + "  validation " + Num(validation_rmse) +
       "  (initial guess " + Num(initial_validation_rmse) + ")\n";
  if (has_truth) {
    r += "  RMSE vs F_true  train " + Num(train_truth_rmse) + "  validation " + Num(validation_truth_rmse) +
         "  (initial guess " + Num(initial_validation_truth_rmse) + ")\n";
  }
  for (const Stage& st : stages) {
    r += std::string("  stage ") + FlsTypeToString(st.type) + " from " + st.start + ": train " +
         Num(st.initial_train_rmse) + " -> " + Num(st.fitted_train_rmse) + ", validation " +
         Num(st.initial_validation_rmse) + " -> " + Num(st.fitted_validation_rmse) +
         (st.fitted_from != st.start ? " (fitted from " + st.fitted_from + ")" : "") +
         (st.kept_start ? " (fit worse: start kept)" : "") + "\n";
  }
  for (const Baseline& b : baselines) {
    r += "  baseline " + b.name + ": RMSE vs y train " + Num(b.train_rmse) + "  validation " + Num(b.validation_rmse);
    if (has_truth) r += "  (vs F_true validation " + Num(b.validation_truth_rmse) + ")";
    r += "\n";
  }
  r += "  differentiator half-window " + Num(half_window_steps) + " median steps";
  if (!window_choice.candidates.empty()) {
    r += " (chosen by GCV of";
    for (size_t k = 0; k < window_choice.candidates.size(); ++k) {
      r += " " + Num(window_choice.candidates[k]) + ":" + Num(window_choice.gcv[k], 3);
    }
    r += ")";
  }
  r += "\n  z3 over validation windows: RMSE " + Num(validation_z3_rmse);
  if (zero_denominators > 0) r += "\n  zero-denominator events: " + std::to_string(zero_denominators);
  return r;
}

std::string IdentifySummary::FullReport() const {
  char buf[256];
  std::string r = BriefReport() + "\n";
  std::snprintf(buf, sizeof buf, "  times: prepare %.3f s, initial guess %.3f s, solve %.3f s\n", prepare_seconds,
                initial_guess_seconds, solve_seconds);
  r += buf;
  std::snprintf(buf, sizeof buf, "  initial guess RMSE vs y: train %.6g validation %.6g\n", initial_train_rmse,
                initial_validation_rmse);
  r += buf;
  return r + solver.FullReport();
}

nlohmann::json IdentifySummary::ToJson() const {
  nlohmann::json j;
  j["type"] = FlsTypeToString(type);
  j["method"] = IdentMethodToString(method);
  j["derivatives"] = IdentDerivativesToString(derivatives);
  j["variable_projection"] = variable_projection;
  j["data"] = source;
  j["inputs"] = inputs;
  j["mfs"] = mfs;
  j["samples"] = {{"total", num_samples}, {"train", num_train}, {"validation", num_validation},
                  {"segments", num_segments}, {"windows", num_windows}};
  j["num_parameters"] = num_parameters;
  j["rmse"] = {{"train", NullableNumber(train_rmse)},
               {"validation", NullableNumber(validation_rmse)},
               {"train_truth", has_truth ? NullableNumber(train_truth_rmse) : nlohmann::json(nullptr)},
               {"validation_truth", has_truth ? NullableNumber(validation_truth_rmse) : nlohmann::json(nullptr)},
               {"validation_z3_windows", NullableNumber(validation_z3_rmse)}};
  j["initial_guess_rmse"] = {{"train", NullableNumber(initial_train_rmse)},
                             {"validation", NullableNumber(initial_validation_rmse)},
                             {"validation_truth", has_truth ? NullableNumber(initial_validation_truth_rmse)
                                                             : nlohmann::json(nullptr)}};
  j["solver"] = {{"brief_report", solver.BriefReport()},
                 {"termination", ceres::TerminationTypeToString(solver.termination_type)},
                 {"iterations", solver.iterations.empty() ? 0 : static_cast<int>(solver.iterations.size()) - 1},
                 {"successful_steps", solver.num_successful_steps},
                 {"initial_cost", solver.initial_cost},
                 {"final_cost", solver.final_cost},
                 {"residual_evaluations", solver.num_residual_evaluations},
                 {"jacobian_evaluations", solver.num_jacobian_evaluations},
                 {"residual_seconds", solver.residual_evaluation_time_in_seconds},
                 {"jacobian_seconds", solver.jacobian_evaluation_time_in_seconds},
                 {"linear_solver_seconds", solver.linear_solver_time_in_seconds}};
  j["zero_denominators"] = zero_denominators;
  j["nested"] = nested;
  j["kept_initial_guess"] = kept_initial_guess;
  j["stages"] = nlohmann::json::array();
  for (const Stage& st : stages) {
    j["stages"].push_back({{"type", FlsTypeToString(st.type)},
                           {"start", st.start},
                           {"fitted_from", st.fitted_from},
                           {"initial_rmse", {{"train", NullableNumber(st.initial_train_rmse)},
                                             {"validation", NullableNumber(st.initial_validation_rmse)}}},
                           {"fitted_rmse", {{"train", NullableNumber(st.fitted_train_rmse)},
                                            {"validation", NullableNumber(st.fitted_validation_rmse)}}},
                           {"kept_start", st.kept_start}});
  }
  j["differentiator"] = {{"half_window_steps", half_window_steps}};
  if (!window_choice.candidates.empty()) {
    j["differentiator"]["candidates"] = window_choice.candidates;
    j["differentiator"]["gcv"] = window_choice.gcv;
  }
  j["baselines"] = nlohmann::json::array();
  for (const Baseline& b : baselines) {
    j["baselines"].push_back({{"name", b.name},
                              {"parameters", b.num_parameters},
                              {"rmse", {{"train", NullableNumber(b.train_rmse)},
                                        {"validation", NullableNumber(b.validation_rmse)},
                                        {"validation_truth", has_truth ? NullableNumber(b.validation_truth_rmse)
                                                                       : nlohmann::json(nullptr)}}}});
  }
  j["seconds"] = {{"prepare", prepare_seconds}, {"initial_guess", initial_guess_seconds}, {"solve", solve_seconds},
                  {"total", total_seconds}};
  return j;
}

namespace {
double RmseAgainst(const FlsModel& model, const IdentData& data, const std::vector<double>& values) {
  FlsEvaluator eval(model);
  double sum = 0.0;
  for (int k = 0; k < data.NumSamples(); ++k) {
    const double e = eval.Evaluate(&data.x[static_cast<size_t>(k) * static_cast<size_t>(data.NumInputs())]) -
                     values[static_cast<size_t>(k)];
    sum += e * e;
  }
  return std::sqrt(sum / data.NumSamples());
}
}  // namespace

double TruthRmse(const FlsModel& model, const IdentData& data) {
  if (!data.HasTruth()) throw std::invalid_argument("TruthRmse: " + data.source + " has no F_true column");
  return RmseAgainst(model, data, data.truth);
}

double TargetRmse(const FlsModel& model, const IdentData& data) { return RmseAgainst(model, data, data.y); }

}  // namespace t3tune
