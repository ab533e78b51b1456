// Time per controller step (issue 6): the generated C (compiled at start-up by the system C compiler, loaded
// with dlopen) against the library's Step, on the same recorded inputs, in the same run. The table at the end
// prints ns/step and the ratio to the library.
//
//   build-deploy/bench/deploy_bench
//
// Inputs: the measurements and reference samples of a closed-loop run of the case study (default preset, an
// estimator with non-zero consequents so the FLS does real work, no noise, 10 001 steps at Ts = 1e-3 s),
// recorded once. Each benchmark iteration replays the whole sequence from the initial state (online
// adaptation on, as deployed); the generated code replays it inside C (CompiledCCode::Replay), so no
// conversion or call through the adapter is timed. Generated variants: double at -O2 (the toolchain's
// default), double at -O3 -march=native, float at -O2. The library is this build's (Release: -O3; its FLS
// kernels pick AVX2/AVX-512 clones at load time).
#include <benchmark/benchmark.h>

#include "recording_reporter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "t3tune/control/controller.hpp"
#include "t3tune/deploy/compiled_c_code.hpp"
#include "t3tune/deploy/controller_c_generator.hpp"
#include "t3tune/dynamics/builtin_plant.hpp"
#include "t3tune/sim/error_dynamics.hpp"
#include "t3tune/dynamics/reference.hpp"
#include "t3tune/sim/rk4.hpp"

namespace t3tune {
namespace {

ControllerConfig BenchConfig() {
  ControllerConfig c = MakeControllerConfig(ControllerPreset::kDefault);
  FlsModel m = c.estimator.model;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (size_t l = 0; l < m.upper_rules.size(); ++l) {
    m.upper_rules[l] = u(rng);
    m.lower_rules[l] = u(rng);
  }
  c.SetEstimatorModel(m);
  return c;
}

struct Recording {
  std::vector<ControllerInput> inputs;
  std::vector<double> rows;  // CompiledCCode::Replay layout, kReplayStride per step
};

// One closed-loop run with the library's controller; every controller input is kept.
Recording Record(const ControllerConfig& config) {
  const UnknownDynamics& plant = *CaseStudyPlant();
  const ErrorDynamics dynamics(plant, *CaseStudyReferencePtr());
  ControllerState state(config);
  ControllerWorkspace ws(config);
  Recording rec;
  double x[kCaseStudyLoopSize] = {1.0, 0.0, 1.0, 0.0};
  for (int k = 0; k <= 10000; ++k) {
    const double t = k * config.ts;
    ControllerInput in;
    in.t = t;
    in.ref = CaseStudyReferencePtr()->Sample(t, &x[3], plant);
    for (int i = 0; i < 3; ++i) in.z[i] = in.ref.zd[i] + x[i];
    const ControllerOutput out = Step(config, in, &state, &ws);
    rec.inputs.push_back(in);
    const ReferenceSample& r = in.ref;
    rec.rows.insert(rec.rows.end(), {t, in.z[0], in.z[1], in.z[2], r.zd[0], r.zd[1], r.zd[2], r.zd_dot[0],
                                     r.zd_dot[1], r.zd_dot[2], r.ud[0], r.ud[1], r.ud_dot[0], r.ud_dot[1]});
    auto rhs = [&](double tt, const double* xx, double* dx) { dynamics(tt, xx, out.u, 0.0, dx); };
    Rk4Step<kCaseStudyLoopSize>(rhs, t, config.ts, x);
  }
  return rec;
}

struct Fixture {
  ControllerConfig config = BenchConfig();
  Recording recording = Record(config);
  std::map<std::string, std::unique_ptr<CompiledCCode>> generated;
};

Fixture& Shared() {
  static Fixture f;
  return f;
}

void BM_Library(benchmark::State& st) {
  Fixture& f = Shared();
  ControllerState state(f.config);
  ControllerWorkspace ws(f.config);
  double sink = 0.0;
  for (auto _ : st) {
    state.Reset(f.config);
    for (const ControllerInput& in : f.recording.inputs) sink += Step(f.config, in, &state, &ws).u[0];
  }
  benchmark::DoNotOptimize(sink);
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(f.recording.inputs.size()));
}

void BM_Generated(benchmark::State& st, const std::string& variant) {
  Fixture& f = Shared();
  CompiledCCode& code = *f.generated.at(variant);
  const int n = static_cast<int>(f.recording.inputs.size());
  std::vector<double> u(static_cast<size_t>(2 * n));
  for (auto _ : st) {
    code.Replay(f.recording.rows.data(), n, u.data());
    benchmark::DoNotOptimize(u.data());
  }
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(n));
}

// Builds the generated variants and checks, before timing anything, that each replays the library's inputs.
void Prepare() {
  Fixture& f = Shared();
  struct Variant {
    const char* name;
    CPrecision precision;
    std::vector<std::string> flags;
  };
  const std::vector<Variant> variants = {
      {"generated_double_O2", CPrecision::kDouble, {}},
      {"generated_double_O3_native", CPrecision::kDouble,
       {"-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O3", "-march=native"}},
      {"generated_float_O2", CPrecision::kFloat, {}}};
  ControllerState state(f.config);
  ControllerWorkspace ws(f.config);
  std::vector<double> u_lib;
  for (const ControllerInput& in : f.recording.inputs) {
    const ControllerOutput out = Step(f.config, in, &state, &ws);
    u_lib.insert(u_lib.end(), out.u, out.u + 2);
  }
  for (const Variant& v : variants) {
    CCodeOptions options;
    options.name = std::string("bench_") + v.name;
    options.precision = v.precision;
    CToolchain tc = CToolchain::FromEnvironment();
    if (!v.flags.empty()) tc.cflags = v.flags;
    auto code = std::make_unique<CompiledCCode>(GenerateControllerC(f.config, options), tc);
    const int n = static_cast<int>(f.recording.inputs.size());
    std::vector<double> u(static_cast<size_t>(2 * n));
    code->Replay(f.recording.rows.data(), n, u.data());
    double worst = 0.0;
    for (size_t k = 0; k < u.size(); ++k) worst = std::max(worst, std::fabs(u[k] - u_lib[k]));
    std::printf("%-28s max |u - u_library| over the replay: %.3g\n", v.name, worst);
    f.generated[v.name] = std::move(code);
  }
}

using RecordingReporter = t3tune::bench::RecordingReporter;

double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

}  // namespace
}  // namespace t3tune

int main(int argc, char** argv) {
  using namespace t3tune;
  if (!t3tune::bench::InitializeWithTableDefaults(&argc, &argv)) return 1;
  Prepare();
  benchmark::RegisterBenchmark("library_step", BM_Library)->ComputeStatistics("min", Min)->Unit(benchmark::kMillisecond);
  for (const auto& entry : Shared().generated) {
    const std::string name = entry.first;
    benchmark::RegisterBenchmark(name.c_str(), [name](benchmark::State& st) { BM_Generated(st, name); })
        ->ComputeStatistics("min", Min)
        ->Unit(benchmark::kMillisecond);
  }
  RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const double steps = static_cast<double>(Shared().recording.inputs.size());
  const auto& ns = reporter.ns();
  auto find = [&](const std::string& k) {
    auto it = ns.find(k);
    return it == ns.end() ? 0.0 : it->second;
  };
  const double lib = find("library_step");
  std::printf("\n%-28s %10s %18s\n", "controller step", "ns/step", "library / this");
  for (const auto& e : ns) {
    // Times are per replay of the whole run, in ms (the unit set above).
    const double per_step = e.second * 1e6 / steps;
    std::printf("%-28s %10.1f %18.2f\n", e.first.c_str(), per_step, lib > 0.0 ? lib / e.second : 0.0);
  }
  benchmark::Shutdown();
  return 0;
}
