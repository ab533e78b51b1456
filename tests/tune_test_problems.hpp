// Analytic tuning problems for the tuner's tests: the tuner is tested on functions with known minima, without
// any simulator. Each scenario is one term; the workspace-per-thread contract is checked on every call.
#pragma once

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "t3tune/tune/tuning_problem.hpp"

namespace t3tune::testing {

// Base: counts calls, checks that no two calls ever share a thread index at the same time, and can raise a
// stop flag after a number of scenario calls (a deterministic stand-in for Ctrl-C).
class CheckedProblem : public TuningProblem {
 public:
  void PrepareThreads(int n) override {
    prepared_threads = n;
    busy_ = std::make_unique<std::atomic<bool>[]>(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) busy_[static_cast<size_t>(i)] = false;
  }
  ScenarioOutcome EvaluateScenario(const std::vector<double>& x, int s, int thread) override {
    if (thread < 0 || thread >= prepared_threads || busy_[static_cast<size_t>(thread)].exchange(true)) {
      workspace_violations.fetch_add(1);
      return Outcome(x, s);
    }
    int seen = max_thread_seen.load();
    while (thread > seen && !max_thread_seen.compare_exchange_weak(seen, thread)) {
    }
    // Uneven work per thread shuffles which thread finishes first; results must not care.
    if (spin_microseconds > 0) Spin(spin_microseconds * (1 + thread));
    ScenarioOutcome o = Outcome(x, s);
    busy_[static_cast<size_t>(thread)] = false;
    const long n = calls.fetch_add(1) + 1;
    if (stop_after_calls > 0 && n >= stop_after_calls && stop_flag != nullptr) {
      stop_flag->store(true);
    }
    return o;
  }
  virtual ScenarioOutcome Outcome(const std::vector<double>& x, int s) const = 0;

  int prepared_threads = 0;
  std::atomic<int> workspace_violations{0};
  std::atomic<int> max_thread_seen{-1};
  std::atomic<long> calls{0};
  long stop_after_calls = 0;
  std::atomic<bool>* stop_flag = nullptr;
  int spin_microseconds = 0;

 private:
  static void Spin(int us) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::microseconds(us);
    while (std::chrono::steady_clock::now() < end) {
    }
  }
  std::unique_ptr<std::atomic<bool>[]> busy_;
};

// Scenario s costs sum_i (t_i - c[s][i])^2 with t_i = x_i, or log10(x_i) for log-scale variables. The mean over
// scenarios is minimal at t_i = mean_s c[s][i], where it equals sum_i var_s(c[s][i]) (population variance).
class QuadraticEnsemble : public CheckedProblem {
 public:
  QuadraticEnsemble(std::vector<TuningVariable> vars, std::vector<std::vector<double>> centres)
      : vars_(std::move(vars)), centres_(std::move(centres)) {}
  std::vector<TuningVariable> Variables() const override { return vars_; }
  int NumScenarios() const override { return static_cast<int>(centres_.size()); }
  std::vector<std::string> TermNames() const override { return {"squared_distance"}; }
  std::string Fingerprint() const override { return "quadratic-ensemble"; }
  double T(size_t i, double x) const { return vars_[i].log_scale ? std::log10(x) : x; }
  ScenarioOutcome Outcome(const std::vector<double>& x, int s) const override {
    ScenarioOutcome o;
    for (size_t i = 0; i < x.size(); ++i) {
      const double d = T(i, x[i]) - centres_[static_cast<size_t>(s)][i];
      o.cost += d * d;
    }
    o.terms = {o.cost};
    return o;
  }

 protected:
  std::vector<TuningVariable> vars_;
  std::vector<std::vector<double>> centres_;
};

// Rosenbrock split into its two squares, one per scenario: the mean is f(x, y) / 2, minimal (0) at (1, 1).
class RosenbrockEnsemble : public CheckedProblem {
 public:
  std::vector<TuningVariable> Variables() const override {
    return {{"x", -2.0, 2.0, -1.2, false}, {"y", -1.0, 3.0, 1.0, false}};
  }
  int NumScenarios() const override { return 2; }
  ScenarioOutcome Outcome(const std::vector<double>& v, int s) const override {
    ScenarioOutcome o;
    o.cost = s == 0 ? (1.0 - v[0]) * (1.0 - v[0]) : 100.0 * (v[1] - v[0] * v[0]) * (v[1] - v[0] * v[0]);
    return o;
  }
};

// A quadratic bowl at (1, 1) whose rollouts blow up for x > 2: scenario 0 reports `diverged` (surviving longer
// the closer x is to 2), scenario 1 returns NaN, scenario 2 +inf. The initial point x = 3.5 is inside the bad
// region, so every scenario of the initial evaluation diverges.
class DivergingBowl : public CheckedProblem {
 public:
  std::vector<TuningVariable> Variables() const override {
    return {{"x", -4.0, 4.0, 3.5, false}, {"y", -4.0, 4.0, -2.0, false}};
  }
  int NumScenarios() const override { return 3; }
  ScenarioOutcome Outcome(const std::vector<double>& v, int s) const override {
    ScenarioOutcome o;
    o.cost = (v[0] - 1.0) * (v[0] - 1.0) + (v[1] - 1.0) * (v[1] - 1.0) + s;
    if (v[0] > 2.0) {
      if (s == 0) {
        o.diverged = true;
        o.progress = std::max(0.0, 1.0 - (v[0] - 2.0) / 2.0);
      } else {
        o.cost = s == 1 ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
      }
    }
    return o;
  }
};

}  // namespace t3tune::testing
