// Nanoseconds per FLS evaluation (issue 2): T1, T2, T3 (K = 3) on a 2-input 5x5 and a 3-input 5x5x5 grid,
// the regressor, T1 / T2 on two inputs forced through the general kernel, the evaluation under each evaluator
// backend this CPU runs (backend/NAME/..., same bits, ratio to portable), a plain generic loop (every MF,
// every rule, std::pow) and, when Debian's libfuzzylite-dev is present, a fuzzylite Takagi-Sugeno engine of
// the T1 grid. All baselines run in the same process on the same
// points; the table at the end prints the ratios.
//
//   build-fls/bench/fls_bench --benchmark_min_time=0.5
//
// Grid: centres evenly spaced on [-2, 2] (spacing 1), wu = 1.5, wl = 1.0 (T1: wl = wu = 1.5, the MFs of the
// upper footprint), default slices of docs/definitions.md#the-fuzzy-system, consequents uniform in [-1, 1] (seed 42), 4096 points
// uniform in [-2, 2]^n (seed 7). Every heap allocation during a timed loop is counted (operator new is replaced
// below) and reported as allocs/eval.
#include <benchmark/benchmark.h>

#include "fls_bench_grid.hpp"
#include "recording_reporter.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "t3tune/fuzzy/evaluator_backend.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/fuzzy/fls_model.hpp"

#ifdef T3TUNE_HAVE_FUZZYLITE
#include <fl/Headers.h>
#endif

namespace {
std::atomic<long long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace t3tune {
namespace {

using bench::BenchModel;
using bench::BenchPoints;
using bench::kNumPoints;

// The baseline a first implementation would write: every MF at every level with std::pow, every rule, no
// sharing between levels. T1 is the plain zero-order Takagi-Sugeno formula (no lower footprint).
class GenericLoop {
 public:
  explicit GenericLoop(const FlsModel& m) : m_(m) {
    size_t total = 0;
    for (const FlsInput& in : m.inputs) total += in.centres.size();
    upper_.resize(total);
    lower_.resize(total);
    xc_.resize(m.inputs.size());
  }

  double Evaluate(const double* x) {
    const size_t n = m_.inputs.size();
    const bool t1 = m_.type == FlsType::kT1;
    for (size_t i = 0; i < n; ++i) {
      const std::vector<double>& c = m_.inputs[i].centres;
      xc_[i] = std::min(std::max(x[i], *std::min_element(c.begin(), c.end())), *std::max_element(c.begin(), c.end()));
    }
    double y = 0.0, total = 0.0;
    for (const FlsSlice& s : m_.slices) {
      for (double a : {s.lower_level, s.upper_level}) {
        size_t k = 0;
        for (size_t i = 0; i < n; ++i) {
          const FlsInput& in = m_.inputs[i];
          for (size_t j = 0; j < in.centres.size(); ++j, ++k) {
            const double dist = std::fabs(xc_[i] - in.centres[j]);
            upper_[k] = 1.0 - std::pow(std::min(1.0, dist / in.upper_widths[j]), 1.0 / a);
            if (!t1) lower_[k] = 1.0 - std::pow(std::min(1.0, dist / in.lower_widths[j]), a);
          }
        }
        double num = 0.0, den = 0.0;
        for (size_t l = 0; l < m_.upper_rules.size(); ++l) {
          double fu = 1.0, fl = 1.0;
          size_t rest = l, offset = upper_.size();
          for (size_t i = n; i-- > 0;) {
            const size_t count = m_.inputs[i].centres.size();
            offset -= count;
            fu *= upper_[offset + rest % count];
            fl *= lower_[offset + rest % count];
            rest /= count;
          }
          num += fu * m_.upper_rules[l];
          den += fu;
          if (!t1) {
            num += fl * m_.lower_rules[l];
            den += fl;
          }
        }
        y += a * (den == 0.0 ? 0.0 : num / den);
        total += a;
      }
    }
    return y / total;
  }

 private:
  const FlsModel& m_;
  std::vector<double> upper_, lower_, xc_;
};

#ifdef T3TUNE_HAVE_FUZZYLITE
// The same T1 grid as a fuzzylite Takagi-Sugeno engine: Triangle terms, AlgebraicProduct conjunction,
// Constant output terms, WeightedAverage defuzzifier; inputs locked to [min c, max c] (the evaluator's clamp, docs/definitions.md).
class FuzzyliteT1 {
 public:
  explicit FuzzyliteT1(const FlsModel& m) : engine_(new fl::Engine("t1")) {
    for (const FlsInput& in : m.inputs) {
      auto* v = new fl::InputVariable(in.name, *std::min_element(in.centres.begin(), in.centres.end()),
                                      *std::max_element(in.centres.begin(), in.centres.end()));
      v->setLockValueInRange(true);
      for (size_t j = 0; j < in.centres.size(); ++j) {
        const double c = in.centres[j], w = in.upper_widths[j];
        v->addTerm(new fl::Triangle("m" + std::to_string(j), c - w, c, c + w));
      }
      engine_->addInputVariable(v);
      inputs_.push_back(v);
    }
    output_ = new fl::OutputVariable("y");
    output_->setDefuzzifier(new fl::WeightedAverage("TakagiSugeno"));
    output_->setAggregation(fl::null);
    output_->setDefaultValue(0.0);
    for (size_t l = 0; l < m.upper_rules.size(); ++l) {
      output_->addTerm(new fl::Constant("r" + std::to_string(l), m.upper_rules[l]));
    }
    engine_->addOutputVariable(output_);
    auto* rules = new fl::RuleBlock("rules");
    rules->setConjunction(new fl::AlgebraicProduct);
    rules->setImplication(new fl::AlgebraicProduct);
    rules->setActivation(new fl::General);
    const size_t n = m.inputs.size();
    for (size_t l = 0; l < m.upper_rules.size(); ++l) {
      std::vector<size_t> j(n);
      size_t rest = l;
      for (size_t i = n; i-- > 0;) {
        j[i] = rest % m.inputs[i].centres.size();
        rest /= m.inputs[i].centres.size();
      }
      std::string text = "if";
      for (size_t i = 0; i < n; ++i) {
        text += (i == 0 ? " " : " and ") + m.inputs[i].name + " is m" + std::to_string(j[i]);
      }
      text += " then y is r" + std::to_string(l);
      rules->addRule(fl::Rule::parse(text, engine_.get()));
    }
    engine_->addRuleBlock(rules);
    std::string status;
    if (!engine_->isReady(&status)) {
      std::fprintf(stderr, "fuzzylite engine not ready: %s\n", status.c_str());
      std::exit(1);
    }
  }

  double Evaluate(const double* x) {
    for (size_t i = 0; i < inputs_.size(); ++i) inputs_[i]->setValue(x[i]);
    engine_->process();
    return output_->getValue();
  }

 private:
  std::unique_ptr<fl::Engine> engine_;
  std::vector<fl::InputVariable*> inputs_;
  fl::OutputVariable* output_ = nullptr;
};
#endif

// Runs `evaluate(x)` over the points; reports allocations per evaluation as a counter.
template <typename F>
void RunOverPoints(benchmark::State& state, int num_inputs, F&& evaluate) {
  const std::vector<double> points = BenchPoints(num_inputs);
  size_t p = 0;
  const long long allocations_before = g_allocations.load();
  for (auto _ : state) {
    benchmark::DoNotOptimize(evaluate(&points[p * static_cast<size_t>(num_inputs)]));
    if (++p == kNumPoints) p = 0;
  }
  state.counters["allocs/eval"] = benchmark::Counter(
      static_cast<double>(g_allocations.load() - allocations_before) / static_cast<double>(state.iterations()));
}

void BM_Evaluator(benchmark::State& state, FlsType type, int num_inputs) {
  FlsEvaluator eval(BenchModel(type, num_inputs));
  RunOverPoints(state, num_inputs, [&](const double* x) { return eval.Evaluate(x); });
}

void BM_EvaluatorRegressor(benchmark::State& state, FlsType type, int num_inputs) {
  FlsEvaluator eval(BenchModel(type, num_inputs));
  FlsRegressor<double> reg(eval.layout());
  RunOverPoints(state, num_inputs, [&](const double* x) {
    const double y = eval.Evaluate(x, &reg);
    benchmark::DoNotOptimize(reg.upper.data());
    return y;
  });
}

// The same evaluation forced through the general kernel (what evaluate/t1 and t2 on two inputs cost without
// the dense AVX-512 kernel): the baseline of that special case, same bits.
void BM_GeneralKernel(benchmark::State& state, FlsType type, int num_inputs) {
  const FlsModel m = BenchModel(type, num_inputs);
  const FlsLayout layout(m);
  const FlsFlatParameters p(m);
  FlsWorkspace<double> ws(layout);
  RunOverPoints(state, num_inputs, [&](const double* x) {
    return fls_internal::EvaluateFlsGeneralKernel(layout, p.View(), x, &ws);
  });
}

// BM_Evaluator under one backend (the process-wide choice, restored afterwards: cases run one at a time).
void BM_Backend(benchmark::State& state, const std::string& backend, FlsType type, int num_inputs) {
  const std::string before = ActiveEvaluatorBackend();
  SetEvaluatorBackend(backend);
  BM_Evaluator(state, type, num_inputs);
  SetEvaluatorBackend(before);
}

void BM_GenericLoop(benchmark::State& state, FlsType type, int num_inputs) {
  const FlsModel m = BenchModel(type, num_inputs);
  GenericLoop loop(m);
  RunOverPoints(state, num_inputs, [&](const double* x) { return loop.Evaluate(x); });
}

#ifdef T3TUNE_HAVE_FUZZYLITE
void BM_Fuzzylite(benchmark::State& state, FlsType, int num_inputs) {
  FuzzyliteT1 engine(BenchModel(FlsType::kT1, num_inputs));
  RunOverPoints(state, num_inputs, [&](const double* x) { return engine.Evaluate(x); });
}
#endif

// Same numbers from every implementation before anything is timed.
void CheckAgreement() {
  for (int n : {2, 3}) {
    for (FlsType type : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
      const FlsModel m = BenchModel(type, n);
      FlsEvaluator eval(m);
      GenericLoop loop(m);
      const std::vector<double> points = BenchPoints(n);
      double diff = 0.0;
      for (int p = 0; p < kNumPoints; ++p) {
        const double* x = &points[static_cast<size_t>(p * n)];
        diff = std::max(diff, std::fabs(eval.Evaluate(x) - loop.Evaluate(x)));
      }
      std::printf("max |evaluator - generic loop|, %s, %d inputs: %.3g\n", FlsTypeToString(type), n, diff);
#ifdef T3TUNE_HAVE_FUZZYLITE
      if (type == FlsType::kT1) {
        FuzzyliteT1 engine(m);
        double fdiff = 0.0;
        for (int p = 0; p < kNumPoints; ++p) {
          const double* x = &points[static_cast<size_t>(p * n)];
          fdiff = std::max(fdiff, std::fabs(eval.Evaluate(x) - engine.Evaluate(x)));
        }
        std::printf("max |evaluator - fuzzylite|,   t1, %d inputs: %.3g\n", n, fdiff);
      }
#endif
    }
  }
}

using RecordingReporter = t3tune::bench::RecordingReporter;

void PrintRatios(const std::map<std::string, double>& ns) {
  std::printf("\n%-30s %10s %16s %16s\n", "case", "ns/eval", "fuzzylite T1 /", "generic loop /");
  for (int n : {2, 3}) {
    const std::string grid = n == 2 ? "5x5" : "5x5x5";
    auto find = [&](const std::string& name) {
      auto it = ns.find(name);
      return it == ns.end() ? 0.0 : it->second;
    };
    const double fuzzylite = find("fuzzylite/t1/" + grid);
    if (fuzzylite > 0) std::printf("%-30s %10.1f\n", ("fuzzylite/t1/" + grid).c_str(), fuzzylite);
    for (const char* t : {"t1", "t2", "t3"}) {
      const std::string loop = std::string("generic_loop/") + t + "/" + grid;
      if (find(loop) > 0) std::printf("%-30s %10.1f\n", loop.c_str(), find(loop));
    }
    for (const char* t : {"t1", "t2", "t3"}) {
      const double generic = find(std::string("generic_loop/") + t + "/" + grid);
      for (const char* kind : {"evaluate", "evaluate+regressor", "general_kernel"}) {
        const std::string name = std::string(kind) + "/" + t + "/" + grid;
        const double v = find(name);
        if (v == 0.0) continue;
        std::printf("%-30s %10.1f %16.1f %16.1f\n", name.c_str(), v, fuzzylite > 0 ? fuzzylite / v : 0.0,
                    generic > 0 ? generic / v : 0.0);
      }
    }
  }
  std::printf("\n%-30s %10s %16s\n", "backend (auto = evaluate)", "ns/eval", "portable /");
  for (int n : {2, 3}) {
    const std::string grid = n == 2 ? "5x5" : "5x5x5";
    for (const char* t : {"t1", "t2", "t3"}) {
      const auto portable = ns.find(std::string("backend/portable/") + t + "/" + grid);
      for (const std::string& b : EvaluatorBackendNames()) {
        const auto it = ns.find("backend/" + b + "/" + t + "/" + grid);
        if (it == ns.end() || portable == ns.end()) continue;
        std::printf("%-30s %10.1f %16.2f\n", it->first.c_str(), it->second, portable->second / it->second);
      }
    }
  }
}

double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

void RegisterAll() {
  auto add = [](const std::string& name, void (*fn)(benchmark::State&, FlsType, int), FlsType type, int n) {
    benchmark::RegisterBenchmark(name.c_str(), fn, type, n)->ComputeStatistics("min", Min);
  };
  for (int n : {2, 3}) {
    const std::string grid = n == 2 ? "5x5" : "5x5x5";
    for (FlsType type : {FlsType::kT1, FlsType::kT2, FlsType::kT3}) {
      const std::string suffix = std::string("/") + FlsTypeToString(type) + "/" + grid;
      add("evaluate" + suffix, BM_Evaluator, type, n);
      add("evaluate+regressor" + suffix, BM_EvaluatorRegressor, type, n);
      add("generic_loop" + suffix, BM_GenericLoop, type, n);
      if (n == 2 && type != FlsType::kT3) add("general_kernel" + suffix, BM_GeneralKernel, type, n);
      for (const std::string& b : EvaluatorBackendNames()) {
        if (!EvaluatorBackendSupported(b)) continue;
        benchmark::RegisterBenchmark(("backend/" + b + suffix).c_str(), BM_Backend, b, type, n)
            ->ComputeStatistics("min", Min);
      }
    }
#ifdef T3TUNE_HAVE_FUZZYLITE
    add("fuzzylite/t1/" + grid, BM_Fuzzylite, FlsType::kT1, n);
#endif
  }
}

}  // namespace
}  // namespace t3tune

int main(int argc, char** argv) {
  if (!t3tune::bench::InitializeWithTableDefaults(&argc, &argv)) return 1;
  t3tune::CheckAgreement();
  t3tune::RegisterAll();
  t3tune::RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  t3tune::PrintRatios(reporter.ns());
  benchmark::Shutdown();
  return 0;
}
