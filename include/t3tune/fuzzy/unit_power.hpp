// d^p for normalised distances d in [0, 1] at exponents p > 0 known in advance (the slice levels a and their
// inverses 1/a of docs/definitions.md#the-fuzzy-system), written once for any scalar (double, ceres::Jet).
//
//   UnitPowerPlan plan({0.2, 0.4, 0.5, 0.7, 0.8, 1.0});   // built once, e.g. by FlsLayout
//   std::vector<double> scratch(UnitPowerScratchSize(plan, count));
//   const double* rows[6];
//   UnitPowerJob<double> job{&plan, d, count, rows};
//   UnitPowers(&job, 1, scratch.data());        // rows[q][m] = d[m]^p_q
//
// Why a plan: pow() dominated the evaluator (six levels, two footprint sides, every active MF). The plan
// builds each exponent, once, from the cheapest pieces:
// - an integer n <= 8: products (d^5 = d^2 * d^3);
// - the sum of two exponents already built: one product (0.4 = 0.2 + 0.2, 0.7 = 0.2 + 0.5, 2.5 = 2 + 0.5);
// - 1/2 and 1/4 from square roots (0.5 = sqrt d, 0.25 = sqrt sqrt d; with no log in the plan, any n + 1/4
//   and n + 1/2 too);
// - otherwise exp(p * log d), log d computed once per distance.
// With the default T3 levels that is one log, one exp, square roots and products per distance and side,
// instead of six pow() calls. Every route agrees with pow() to 1e-14 relative or 1e-16 absolute (exp(p log d)
// loses relative accuracy as |p log d| grows, only for powers far below what 1 - d^p resolves).
// Per job, its logs run as one batch, then all its exps as one (vectorised in the double evaluator).
// d == 0 (an input exactly at a centre) gives 0 with zero derivative, as docs/definitions.md#the-fuzzy-system asks, so a Jet never
// meets log(0) or 0 * inf.
#pragma once

#include <cmath>
#include <vector>

namespace t3tune {

// What a direct d^p kernel needs for one exponent p <= UnitPowSeries::kMaxExponent (the AVX-512 evaluator's
// route for the plan's exp ops, poly_math's PowSeries): with d = 2^e * m, m in [1, 2), and c_i the reciprocal
// of the midpoint of m's sixteenth i,
//   d^p = 2^(p e) * c_i^(-p) * (1 + t)^p,   t = m c_i - 1, |t| < 1/32,
// the binomial series of (1 + t)^p truncated after t^10 (error < 1e-18 for p <= 2). Its chain of dependent
// operations is about a third of exp(p * log d)'s, and it is more accurate where |p log d| is large.
struct UnitPowSeries {
  static constexpr int kTable = 16;
  static constexpr int kDegree = 10;
  static constexpr double kMaxExponent = 2.0;
  static constexpr double Reciprocal(int i) { return 1.0 / (1.0 + (i + 0.5) / kTable); }  // c_i
  double p = 1.0;
  double scale[kTable] = {};        // c_i^(-p)
  double coef[kDegree + 1] = {};    // C(p, k), coef[0] = 1
  explicit UnitPowSeries(double exponent = 1.0);
};

class UnitPowerPlan {
 public:
  // Ops read and write rows of one job's scratch: row 0 = d (zeros replaced by 1), row 1 = log d, rows
  // 2 .. 1 + NumExp() the exp results (one Exp batch), then one row per other op in dependency order.
  struct Op {
    enum class Kind { kExp, kSqrt, kProduct };
    Kind kind = Kind::kExp;
    int dest = 0, a = 0, b = 0;  // rows: result; operands (kSqrt uses a, kProduct a * b)
    double exponent = 1.0;       // the power of d this op produces
  };

  UnitPowerPlan() = default;
  explicit UnitPowerPlan(const std::vector<double>& exponents);

  int NumOutputs() const { return static_cast<int>(output_row_.size()); }
  int NumExp() const { return num_exp_; }
  // Rows of scratch per distance: d, log d, one per op.
  int NumRows() const { return static_cast<int>(ops_.size()) + 2; }
  // The single exponent 1 (levels {1}: T1, T2): d itself, no work.
  bool IsIdentity() const { return ops_.empty() && output_row_.size() == 1 && output_row_[0] == 0; }
  const std::vector<Op>& ops() const { return ops_; }                 // exp ops first, then dependency order
  // Per exp op (ops()[k], k < NumExp()): the direct route's tables; usable when every exp op's exponent is at
  // most UnitPowSeries::kMaxExponent (always so for the default levels).
  const std::vector<UnitPowSeries>& series() const { return series_; }
  bool SeriesUsable() const { return series_usable_; }
  // Which compiled program (unit_power_program below) the ops after the exp ops match, or -1 (the interpreter).
  int program() const { return program_; }
  const std::vector<int>& output_row() const { return output_row_; }  // the row holding d^p_q

 private:
  struct Node {  // an exponent being planned; operands are node indices, node 0 is d itself
    Op::Kind kind;
    int a, b;
    double exponent;
  };
  int Find(double p) const;
  int Build(double p);
  int Add(Node node);

  std::vector<Node> nodes_;
  std::vector<Op> ops_;
  std::vector<int> output_row_;
  std::vector<UnitPowSeries> series_;
  bool series_usable_ = true;
  int program_ = -1;
  int num_exp_ = 0;
  bool use_log_ = false;
};

// Compiled programs for the plans of the default T3 levels (as Ceres compiles its Schur eliminator for common
// block sizes): the ops after the exp ops, as the plan builds them for {0.2, 0.4, 0.5, 0.7, 0.8, 1} and their
// inverses, run with every row at a compile-time offset, so that the compiler keeps the rows in registers
// (measured: about 20 ns of a 150 ns T3 evaluation, against the interpreter in RunUnitPowerPlan). A plan uses
// one only when its ops match exactly (UnitPowerPlan::program()); any other plan runs the interpreter, with the
// same results.
namespace unit_power_program {
using Kind = UnitPowerPlan::Op::Kind;
inline constexpr UnitPowerPlan::Op kDefaultUpper[] = {
    {Kind::kSqrt, 3, 0, 0, 0.5},    {Kind::kSqrt, 4, 3, 0, 0.25},   {Kind::kProduct, 5, 0, 4, 1.25},
    {Kind::kProduct, 6, 0, 0, 2.0}, {Kind::kProduct, 7, 3, 6, 2.5}, {Kind::kProduct, 8, 0, 6, 3.0},
    {Kind::kProduct, 9, 6, 8, 5.0}};
inline constexpr UnitPowerPlan::Op kDefaultLower[] = {{Kind::kProduct, 3, 2, 2, 0.4},
                                                      {Kind::kSqrt, 4, 0, 0, 0.5},
                                                      {Kind::kProduct, 5, 2, 4, 0.7},
                                                      {Kind::kProduct, 6, 3, 3, 0.8}};
template <int kSize>
constexpr int Size(const UnitPowerPlan::Op (&)[kSize]) {
  return kSize;
}
struct Entry {
  const UnitPowerPlan::Op* ops;
  int size;
};
inline constexpr Entry kPrograms[] = {{kDefaultUpper, Size(kDefaultUpper)}, {kDefaultLower, Size(kDefaultLower)}};

// One non-exp op over rows of kWidth values: r = sqrt(ra) or ra * rb. Through a local: r may alias ra or rb
// only as whole rows, never partly, but the compiler cannot know.
template <typename T, int kWidth>
inline void RunOp(bool root, const T* ra, const T* rb, T* r) {
  using std::sqrt;
  T v[kWidth];
  if (root) {
    for (int m = 0; m < kWidth; ++m) v[m] = sqrt(ra[m]);
  } else {
    for (int m = 0; m < kWidth; ++m) v[m] = ra[m] * rb[m];
  }
  for (int m = 0; m < kWidth; ++m) r[m] = v[m];
}

// Op k of program `ops` and the rest, over rows of kWidth values (every row offset a constant).
template <typename T, int kWidth, const UnitPowerPlan::Op* ops, int kSize, int k = 0>
inline void Run(T* base) {
  if constexpr (k < kSize) {
    constexpr UnitPowerPlan::Op op = ops[k];
    RunOp<T, kWidth>(op.kind == Kind::kSqrt, base + op.a * kWidth, base + op.b * kWidth, base + op.dest * kWidth);
    Run<T, kWidth, ops, kSize, k + 1>(base);
  }
}
}  // namespace unit_power_program

// Batches are padded to whole chunks of kUnitPowerChunk values (the vector kernels then run no scalar tail).
constexpr int kUnitPowerChunk = 8;
inline int PaddedCount(int count) { return (count + kUnitPowerChunk - 1) / kUnitPowerChunk * kUnitPowerChunk; }

// log and exp over a batch of PaddedCount(count) values (in == out allowed; the padding is overwritten).
// StdBatchMath is the policy UnitPowers uses by default: the C library, or ceres' Jet functions by ADL.
// A policy with kDirectPow also has Pow(d, count, series, out): d^series.p without log and exp.
struct StdBatchMath {
  static constexpr bool kDirectPow = false;
  // The evaluator's multiply-adds (rule sums, type reduction): a * b + c, two roundings (Jets, and the
  // first-order consequents' double path, which is compiled for plain x86-64 on every backend).
  template <typename T>
  static T MulAdd(const T& a, const T& b, const T& c) {
    return a * b + c;
  }
  template <typename T>
  static void Log(const T* in, int count, T* out) {
    using std::log;
    for (int m = 0; m < count; ++m) out[m] = log(in[m]);
  }
  template <typename T>
  static void Exp(const T* in, int count, T* out) {
    using std::exp;
    for (int m = 0; m < count; ++m) out[m] = exp(in[m]);
  }
};
// Double batches (batch_math.cpp): the double evaluator's polynomial kernels (it inlines the same ones,
// fls_evaluator.cpp), vectorised on CPUs with AVX2 + FMA or AVX-512; the same bits on every evaluator backend.
void BatchLog(const double* in, int count, double* out);  // in > 0
void BatchExp(const double* in, int count, double* out);  // underflows to 0 below about -745
// d^series.p for d in (0, 1] over PaddedCount(count) values: the double evaluator's direct route (the
// binomial series of UnitPowSeries). For tests and benchmarks of that route.
void BatchPowSeries(const UnitPowSeries& series, const double* d, int count, double* out);

// Scratch values UnitPowers needs for up to max_count distances.
inline int UnitPowerScratchSize(const UnitPowerPlan& plan, int max_count) {
  return PaddedCount(max_count) * plan.NumRows();
}

// r[m] = f(m) for m < n (a multiple of kUnitPowerChunk), in fixed-size chunks: the compiler turns each chunk
// into straight vector code, and since a chunk is read before it is written, r may alias f's inputs.
template <typename T, typename F>
inline void FillChunks(T* r, int n, F&& f) {
  for (int c = 0; c < n; c += kUnitPowerChunk) {
    T chunk[kUnitPowerChunk];
    for (int k = 0; k < kUnitPowerChunk; ++k) chunk[k] = f(c + k);
    for (int k = 0; k < kUnitPowerChunk; ++k) r[c + k] = chunk[k];
  }
}

// One batch of distances for one plan. UnitPowers sets out[q] to the row of d^p_q: out[q][m] = d[m]^p_q.
template <typename T>
struct UnitPowerJob {
  const UnitPowerPlan* plan = nullptr;
  const T* d = nullptr;  // PaddedCount(count) finite values; those past count are ignored
  int count = 0;
  const T** out = nullptr;  // plan->NumOutputs() pointers, into the scratch
};

// The plan's rows over `width` columns (kWidth > 0 fixes it at compile time, for straight vector code): row r
// of column m is base[r * width + m]; row 0 must hold the distances with zeros replaced by 1 (so that log and
// sqrt stay finite, Jets too). Fills row 1 (log d, when the plan needs it) and every op's row. Math supplies
// the batches; with PolyBatchMath, width must be a multiple of kUnitPowerChunk. With a kDirectPow policy and
// a plan whose series are usable, the exp ops are direct powers of row 0 and row 1 is left alone.
template <typename T, typename Math, int kWidth = 0>
inline void RunUnitPowerPlan(const UnitPowerPlan& plan, T* base, int width_dynamic) {
  using std::sqrt;
  using Kind = UnitPowerPlan::Op::Kind;
  const int width = kWidth > 0 ? kWidth : width_dynamic;
  const int num_exp = plan.NumExp();
  const UnitPowerPlan::Op* ops = plan.ops().data();
  bool direct = false;
  if constexpr (Math::kDirectPow) direct = plan.SeriesUsable();
  if (num_exp > 0 && direct) {
    if constexpr (Math::kDirectPow) {
      for (int k = 0; k < num_exp; ++k) {
        Math::Pow(base, width, plan.series()[static_cast<size_t>(k)], base + (2 + k) * width);
      }
    }
  } else if (num_exp > 0) {
    const T* safe = base;
    T* const logs = base + width;
    Math::Log(safe, width, logs);
    for (int k = 0; k < num_exp; ++k) {
      const double p = ops[k].exponent;
      T* r = base + (2 + k) * width;
      if constexpr (kWidth > 0) {
        T v[kWidth];  // through a local, as below: written as one whole row
        for (int m = 0; m < kWidth; ++m) v[m] = T(p * logs[m]);
        for (int m = 0; m < kWidth; ++m) r[m] = v[m];
      } else {
        FillChunks(r, width, [&](int m) { return T(p * logs[m]); });
      }
    }
    Math::Exp(base + 2 * width, num_exp * width, base + 2 * width);  // the exp rows are consecutive
  }
  if constexpr (kWidth > 0) {
    namespace program = unit_power_program;
    static_assert(sizeof(program::kPrograms) / sizeof(program::kPrograms[0]) == 2, "one case per program");
    switch (plan.program()) {
      case 0: return program::Run<T, kWidth, program::kDefaultUpper, program::Size(program::kDefaultUpper)>(base);
      case 1: return program::Run<T, kWidth, program::kDefaultLower, program::Size(program::kDefaultLower)>(base);
      default: break;
    }
  }
  const int num_ops = static_cast<int>(plan.ops().size());
  for (int k = num_exp; k < num_ops; ++k) {
    T* r = base + ops[k].dest * width;
    const T* ra = base + ops[k].a * width;
    const T* rb = base + ops[k].b * width;
    const bool root = ops[k].kind == Kind::kSqrt;
    if constexpr (kWidth > 0) {
      unit_power_program::RunOp<T, kWidth>(root, ra, rb, r);
    } else if (root) {
      FillChunks(r, width, [&](int m) { return T(sqrt(ra[m])); });
    } else {
      FillChunks(r, width, [&](int m) { return T(ra[m] * rb[m]); });
    }
  }
}

// Runs the jobs one after the other (their batches are independent, so the CPU overlaps them). scratch: the
// sum over the jobs of UnitPowerScratchSize(plan, count); job j's rows are consecutive, numbered as in
// UnitPowerPlan::Op. Op-major: each op runs over a whole padded row, so the plan is read once per
// call, not per distance. Math supplies the batches (StdBatchMath, or the double evaluator's kernels).
template <typename T, typename Math = StdBatchMath>
void UnitPowers(const UnitPowerJob<T>* jobs, int num_jobs, T* scratch) {
  T* base = scratch;
  for (int j = 0; j < num_jobs; ++j) {
    const UnitPowerPlan& plan = *jobs[j].plan;
    const int count = jobs[j].count;
    const int stride = PaddedCount(count);
    const T* d = jobs[j].d;
    // Zeros become 1 so that log and sqrt stay finite (Jets too); the results are fixed up at the end. The
    // padding past count reads whatever finite values d holds there (see UnitPowerJob).
    bool any_zero = false;
    for (int m = 0; m < count; ++m) any_zero = any_zero || d[m] == T(0.0);
    FillChunks(base, stride, [&](int m) { return d[m] == T(0.0) ? T(1.0) : d[m]; });
    RunUnitPowerPlan<T, Math>(plan, base, stride);
    const int* out_row = plan.output_row().data();
    const int nq = plan.NumOutputs();
    for (int q = 0; q < nq; ++q) jobs[j].out[q] = base + out_row[q] * stride;
    if (any_zero) {
      for (int m = 0; m < count; ++m) {
        if (d[m] == T(0.0)) {
          for (int q = 0; q < nq; ++q) base[out_row[q] * stride + m] = T(0.0);
        }
      }
    }
    base += plan.NumRows() * stride;
  }
}

// d^p for a single exponent (plots, tests, membership.hpp): builds a one-exponent plan, so it allocates;
// the evaluator uses the layout's prebuilt plans instead.
template <typename T>
inline T UnitPower(const T& d, double p) {
  const UnitPowerPlan plan({p});
  std::vector<T> scratch(static_cast<size_t>(UnitPowerScratchSize(plan, 1)));
  std::vector<T> padded(static_cast<size_t>(PaddedCount(1)), d);
  const T* out = nullptr;
  const UnitPowerJob<T> job{&plan, padded.data(), 1, &out};
  UnitPowers(&job, 1, scratch.data());
  return out[0];
}

}  // namespace t3tune
