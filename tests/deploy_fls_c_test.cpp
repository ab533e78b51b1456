// Generated C for the FLS (docs/definitions.md#the-fuzzy-system; docs/deploy.md): compiles warning-free as C99 and as C++, needs nothing but
// libm, and agrees with EvaluateFls (value and regressor) on 100 000 random inputs per model.
//
// How the generated code is called: it is generated at test time from the current generator, written to a
// scratch directory, compiled by the system C compiler with the strict flags and loaded with dlopen
// (CompiledCCode). A committed generated file compiled into the test binary would test a snapshot, not the
// generator, and would go stale silently whenever the generator, the evaluator or a model changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "t3tune/deploy/c_toolchain.hpp"
#include "t3tune/deploy/compiled_c_code.hpp"
#include "t3tune/deploy/fls_c_generator.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"

namespace t3tune {
namespace {

// Symbols an object of generated code may need: libm, and the block copies a compiler may emit for loops.
const std::set<std::string> kAllowedSymbols = {"sqrt", "exp", "log", "pow", "fabs", "sqrtf", "expf", "logf",
                                               "powf", "fabsf", "memcpy", "memset", "memmove",
                                               "_GLOBAL_OFFSET_TABLE_"};
const char* const kForbiddenSymbols[] = {"malloc", "calloc", "realloc", "free",  "printf", "fprintf",
                                         "puts",   "fopen",  "fwrite",  "fputs", "sprintf", "snprintf",
                                         "putchar", "fflush", "abort", "exit", "__stack_chk_fail"};

FlsModel RandomiseNumbers(FlsModel m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), frac(0.35, 1.0);
  for (FlsInput& in : m.inputs) {
    for (size_t j = 0; j < in.centres.size(); ++j) {
      in.centres[j] += 0.15 * u(rng);
      in.upper_widths[j] *= 1.0 + 0.3 * u(rng);
      in.lower_widths[j] = m.type == FlsType::kT1 ? in.upper_widths[j] : in.upper_widths[j] * frac(rng);
    }
  }
  for (size_t l = 0; l < m.upper_rules.size(); ++l) {
    m.upper_rules[l] = 2.0 * u(rng);
    m.lower_rules[l] = m.type == FlsType::kT1 ? m.upper_rules[l] : 2.0 * u(rng);
  }
  return m;
}

struct Case {
  std::string name;
  FlsModel model;
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  cases.push_back({"t3_default", RandomiseNumbers(FlsModel::MakeGrid(FlsType::kT3, {"e1", "e3"},
                                                                      {{-2.0, 2.0}, {-2.0, 2.0}}, {5, 5}), 1)});
  FlsModel odd = FlsModel::MakeGrid(FlsType::kT3, {"a", "b", "c"}, {{-1.0, 1.0}, {-3.0, 2.0}, {0.0, 1.0}}, {3, 4, 2});
  odd.slices = {{0.3, 0.45}, {0.6, 0.9}, {0.7, 1.0}};  // exponents that need exp(p log d), products, roots
  cases.push_back({"t3_odd_levels", RandomiseNumbers(odd, 2)});
  cases.push_back({"t2", RandomiseNumbers(FlsModel::MakeGrid(FlsType::kT2, {"x", "y"}, {{-2.0, 2.0}, {0.0, 4.0}},
                                                            {4, 6}), 3)});
  cases.push_back({"t1", RandomiseNumbers(FlsModel::MakeGrid(FlsType::kT1, {"x", "y"}, {{-2.0, 2.0}, {-1.0, 1.0}},
                                                            {5, 3}), 4)});
  cases.push_back({"t3_one_input", RandomiseNumbers(FlsModel::MakeGrid(FlsType::kT3, {"x"}, {{-2.0, 2.0}}, {7}), 5)});
  // Narrow supports leave gaps: many inputs meet a zero denominator (y = 0) or an empty lower footprint.
  cases.push_back({"t3_gaps", RandomiseNumbers(FlsModel::MakeGrid(FlsType::kT3, {"x", "y"}, {{-2.0, 2.0}, {-2.0, 2.0}},
                                                                 {4, 4}, 0.4, 0.25), 6)});
  // First-order (Takagi-Sugeno) consequents of every type, and the other T3 output readings.
  cases.push_back({"t3_first_order", RandomiseNumbers(FlsModel::MakeGrid(FlsType::kT3, {"a", "b", "c"},
                                                                         {{-1.0, 1.0}, {-2.0, 2.0}, {0.0, 1.0}},
                                                                         {3, 3, 3})
                                                          .WithFirstOrderConsequents(),
                                                      7)});
  cases.push_back({"t2_first_order", RandomiseNumbers(FlsModel::MakeGrid(FlsType::kT2, {"x", "y"},
                                                                         {{-2.0, 2.0}, {0.0, 4.0}}, {4, 3}, 0.4, 0.25)
                                                          .WithFirstOrderConsequents(),
                                                      8)});
  cases.push_back({"t1_first_order", RandomiseNumbers(FlsModel::MakeGrid(FlsType::kT1, {"x"}, {{-2.0, 2.0}}, {5})
                                                          .WithFirstOrderConsequents(),
                                                      9)});
  for (OutputReading reading : {OutputReading::kInverseLevel, OutputReading::kCrossWeighted}) {
    FlsModel m = FlsModel::MakeGrid(FlsType::kT3, {"e1", "e3"}, {{-2.0, 2.0}, {-2.0, 2.0}}, {4, 4});
    m.output_reading = reading;
    cases.push_back({std::string("t3_") + (reading == OutputReading::kInverseLevel ? "inverse" : "cross"),
                     RandomiseNumbers(m, 10)});
  }
  return cases;
}

// Inputs over and beyond the centre range (clamping), exactly at centres (d == 0), exactly at support ends
// (|x - c| == w is outside), and NaN.
std::vector<double> RandomInput(const FlsModel& m, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> x;
  for (const FlsInput& in : m.inputs) {
    const double lo = *std::min_element(in.centres.begin(), in.centres.end());
    const double hi = *std::max_element(in.centres.begin(), in.centres.end());
    const double r = unit(*rng);
    const size_t j = static_cast<size_t>(unit(*rng) * static_cast<double>(in.centres.size())) % in.centres.size();
    if (r < 0.8) {
      x.push_back(lo - 0.25 * (hi - lo) + 1.5 * (hi - lo) * unit(*rng));
    } else if (r < 0.9) {
      x.push_back(in.centres[j]);
    } else if (r < 0.95) {
      x.push_back(in.centres[j] + (unit(*rng) < 0.5 ? -1.0 : 1.0) * in.upper_widths[j]);
    } else if (r < 0.9995) {
      x.push_back(in.centres[j] + (unit(*rng) < 0.5 ? -1.0 : 1.0) * in.lower_widths[j]);
    } else {
      x.push_back(std::numeric_limits<double>::quiet_NaN());
    }
  }
  return x;
}

bool Close(double a, double b, double tol) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::fabs(a - b) <= tol * std::max(1.0, std::fabs(b));
}

void ExpectOnlyLibmSymbols(const std::string& object) {
  const std::vector<std::string> symbols = UndefinedSymbols(CToolchain(), object);
  for (const std::string& s : symbols) EXPECT_EQ(kAllowedSymbols.count(s), 1u) << object << " needs " << s;
  for (const char* f : kForbiddenSymbols) {
    EXPECT_EQ(std::count(symbols.begin(), symbols.end(), f), 0) << object << " references " << f;
  }
}

void CompileAsCxx(const CCode& code, const std::string& dir) {
  WriteCCode(dir, code, false);
  CToolchain cxx;
  cxx.cc = "c++";
  CompileCObject(cxx, dir + "/" + code.SourceFileName(), dir + "/cxx.o",
                 {"-x", "c++", "-std=c++11", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O2"});
}

// Largest |difference| (relative above 1) between the generated code and EvaluateFls over `n` inputs.
struct Parity {
  double max_y = 0.0, max_xi = 0.0;
  long nan = 0, zero_denominators = 0, mismatches = 0;
};

Parity Compare(const FlsModel& model, const CompiledCCode& compiled, int n, double tol, std::uint64_t seed) {
  const FlsLayout layout(model);
  const FlsFlatParameters flat(model);
  FlsWorkspace<double> ws(layout);
  FlsRegressor<double> reg(layout);
  const size_t m = static_cast<size_t>(layout.NumRuleParameters());  // first order: terms per rule
  std::vector<double> xu(m), xl(m);
  std::mt19937_64 rng(seed);
  Parity p;
  for (int k = 0; k < n; ++k) {
    const std::vector<double> x = RandomInput(model, &rng);
    const bool with_regressor = k % 2 == 0;
    const double y_lib = EvaluateFls(layout, flat.View(), x.data(), &ws, with_regressor ? &reg : nullptr);
    const double y_c = with_regressor ? compiled.Fls(x.data(), model.upper_rules.data(), model.lower_rules.data(),
                                                     xu.data(), xl.data())
                                      : compiled.Fls(x.data(), model.upper_rules.data(), model.lower_rules.data());
    p.nan += std::isnan(y_lib);
    bool ok = Close(y_c, y_lib, tol);
    if (!std::isnan(y_lib)) p.max_y = std::max(p.max_y, std::fabs(y_c - y_lib) / std::max(1.0, std::fabs(y_lib)));
    if (with_regressor) {
      for (size_t l = 0; l < m; ++l) {
        ok = ok && Close(xu[l], reg.upper[l], tol) && Close(xl[l], reg.lower[l], tol);
        if (!std::isnan(reg.upper[l])) {
          p.max_xi = std::max({p.max_xi, std::fabs(xu[l] - reg.upper[l]), std::fabs(xl[l] - reg.lower[l])});
        }
      }
    }
    if (!ok && p.mismatches++ < 5) {
      ADD_FAILURE() << "input " << k << ": x0 = " << x[0] << " y_c = " << y_c << " y_lib = " << y_lib;
    }
  }
  p.zero_denominators = ws.zero_denominators;
  return p;
}

TEST(DeployFlsC, GeneratedCodeCompilesStrictlyNeedsOnlyLibmAndMatchesEvaluateFls) {
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    CCodeOptions options;
    options.name = "fls_" + c.name;
    const CCode code = GenerateFlsC(c.model, options);
    CompiledCCode compiled(code);  // cc -std=c99 -pedantic -Wall -Wextra -Werror -O2
    EXPECT_EQ(compiled.num_inputs(), c.model.NumInputs());
    EXPECT_EQ(compiled.num_rules(), c.model.NumRules());
    ExpectOnlyLibmSymbols(compiled.object_path());
    ScratchDirectory dir("t3tune-fls-cxx");
    CompileAsCxx(code, dir.path());
    ExpectOnlyLibmSymbols(dir.path() + "/cxx.o");

    const Parity p = Compare(c.model, compiled, 100000, 1e-12, 77);
    EXPECT_EQ(p.mismatches, 0);
    EXPECT_GT(p.nan, 0);  // the NaN inputs were exercised
    std::printf("[ parity  ] %-14s max |dy| %.3g, max |dxi| %.3g over 100000 inputs (%ld zero denominators)\n",
                c.name.c_str(), p.max_y, p.max_xi, static_cast<long>(p.zero_denominators));
    if (c.name == "t3_gaps") {
      EXPECT_GT(p.zero_denominators, 1000);
    }
  }
}

TEST(DeployFlsC, ConsequentsTablesReproduceTheModelFile) {
  const Case c = Cases()[0];
  CCodeOptions options;
  options.name = "fls_tables";
  const CCode code = GenerateFlsC(c.model, options);
  // NAME_fls(x, NAME_upper_rules, NAME_lower_rules, NULL, NULL) is the model's value: check through a tiny
  // C program built against the header, which also exercises the header-only form in C and in C++.
  ScratchDirectory dir("t3tune-fls-main");
  std::ofstream(dir.path() + "/fls_tables.h") << code.HeaderOnly();
  const char* main_c =
      "#include <stdio.h>\n#define fls_tables_IMPLEMENTATION\n#include \"fls_tables.h\"\n"
      "int main(void) {\n  const fls_tables_real x[2] = {0.3, -1.1};\n"
      "  printf(\"%.17g\\n\", fls_tables_fls(x, fls_tables_upper_rules, fls_tables_lower_rules, NULL, NULL));\n"
      "  return 0;\n}\n";
  std::ofstream(dir.path() + "/main.c") << main_c;
  FlsEvaluator eval(c.model);
  const double x[2] = {0.3, -1.1};
  const double expected = eval.Evaluate(x);
  for (const std::vector<std::string>& compiler :
       {std::vector<std::string>{"cc", "-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror"},
        std::vector<std::string>{"c++", "-x", "c++", "-std=c++11", "-pedantic", "-Wall", "-Wextra", "-Werror"}}) {
    std::vector<std::string> argv = compiler;
    argv.insert(argv.end(), {dir.path() + "/main.c", "-o", dir.path() + "/main", "-lm"});
    const ProgramResult build = RunProgram(argv);
    ASSERT_EQ(build.exit_code, 0) << build.output;
    const ProgramResult run = RunProgram({dir.path() + "/main"});
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NEAR(std::stod(run.output), expected, 1e-12) << compiler[0];
  }
}

TEST(DeployFlsC, FloatPrecisionCompilesAndStaysCloseToTheDoubleLibrary) {
  const Case c = Cases()[0];
  CCodeOptions options;
  options.name = "fls_float";
  options.precision = CPrecision::kFloat;
  const CCode code = GenerateFlsC(c.model, options);
  EXPECT_NE(code.header.find("typedef float fls_float_real;"), std::string::npos);
  EXPECT_NE(code.implementation.find("#define fls_float_SQRT sqrtf"), std::string::npos);
  CompiledCCode compiled(code);
  ExpectOnlyLibmSymbols(compiled.object_path());
  // Float carries 24 bits: the evaluation (a few dozen operations on values of order 1, consequents up to 2)
  // stays within a few 1e-7; 2e-5 leaves room for an unlucky product chain and still catches a wrong table.
  const Parity p = Compare(c.model, compiled, 20000, 2e-5, 78);
  EXPECT_EQ(p.mismatches, 0);
  EXPECT_GT(p.max_y, 0.0);  // it really ran in float
  std::printf("[ parity  ] float: max |dy| %.3g, max |dxi| %.3g over 20000 inputs\n", p.max_y, p.max_xi);
}

TEST(DeployFlsC, RejectsInvalidNamesAndModels) {
  CCodeOptions options;
  options.name = "1bad";
  const FlsModel m = FlsModel::MakeGrid(FlsType::kT3, {"x"}, {{-1.0, 1.0}}, {3});
  EXPECT_THROW(GenerateFlsC(m, options), std::invalid_argument);
  options.name = "ok";
  FlsModel broken = m;
  broken.upper_rules.pop_back();
  EXPECT_THROW(GenerateFlsC(broken, options), std::invalid_argument);
  options.precision = CPrecision::kFloat;
  FlsModel huge = m;
  huge.upper_rules[0] = huge.lower_rules[0] = 1e300;
  EXPECT_THROW(GenerateFlsC(huge, options), std::invalid_argument);
}

}  // namespace
}  // namespace t3tune
