#include "t3tune/ident/fls_shape_gradient.hpp"

#include <cmath>
#include <limits>

#include "t3tune/fuzzy/unit_power.hpp"

namespace t3tune {
namespace {

// The vectorised double batches of unit_power.hpp (the evaluator's kernels).
struct VectorBatchMath {
  static constexpr bool kDirectPow = false;
  static void Log(const double* in, int count, double* out) { BatchLog(in, count, out); }
  static void Exp(const double* in, int count, double* out) { BatchExp(in, count, out); }
};

}  // namespace

FlsShapeGradient::FlsShapeGradient(const FlsParameterVector& pv)
    : pv_(pv), n_(pv.layout().NumInputs()), nr_(pv.layout().NumLevels()), tied_(pv.Tied()) {
  const FlsLayout& layout = pv.layout();
  for (double a : layout.levels) {
    upper_exponents_.push_back(1.0 / a);  // as FlsLayout builds its upper plan
    lower_exponents_.push_back(a);
  }
  const size_t nmf = static_cast<size_t>(pv.NumMfs());
  centres_.resize(nmf);
  upper_widths_.resize(nmf);
  lower_widths_.resize(nmf);
  ratio_slope_.resize(nmf);
  clamp_.resize(static_cast<size_t>(n_));
  Resize(&upper_);
  Resize(&lower_);
  power_scratch_.resize(static_cast<size_t>(UnitPowerScratchSize(layout.upper_powers, pv.NumMfs()) +
                                            UnitPowerScratchSize(layout.lower_powers, pv.NumMfs())));
  gain_.resize(static_cast<size_t>(nr_));
  ratio_.resize(static_cast<size_t>(nr_));
  upper_rows_.resize(static_cast<size_t>(nr_));
  lower_rows_.resize(static_cast<size_t>(nr_));
  odometer_.resize(static_cast<size_t>(n_));
  slot_.resize(static_cast<size_t>(n_));
  prefix_.resize(static_cast<size_t>(n_ + 1));
  suffix_.resize(static_cast<size_t>(n_ + 1));
}

void FlsShapeGradient::Resize(Side* side) const {
  const size_t nmf = static_cast<size_t>(pv_.NumMfs()), n = static_cast<size_t>(n_), nr = static_cast<size_t>(nr_);
  side->first.assign(n, 0);
  side->count.assign(n, 0);
  side->mf.assign(nmf, 0);
  side->local.assign(nmf, 0);
  side->d.assign(static_cast<size_t>(PaddedCount(pv_.NumMfs())), 0.0);  // UnitPowers reads whole chunks
  side->sign.assign(nmf, 0.0);
  side->value.assign(nmf * nr, 0.0);
  side->slope.assign(nmf * nr, 0.0);
  side->partial.assign(nmf * nr, 0.0);
  side->sum.assign(n * nr, 0.0);
  side->others.assign(n * nr, 0.0);
  side->numerator.assign(nr, 0.0);
  side->product.assign(nr, 0.0);
}

void FlsShapeGradient::SetParameters(const double* shape, const double* consequents) {
  const int nmf = pv_.NumMfs();
  for (int j = 0; j < nmf; ++j) {
    const size_t u = static_cast<size_t>(j);
    centres_[u] = shape[pv_.CentreIndex(j)];
    upper_widths_[u] = std::exp(shape[pv_.LogWidthIndex(j)]);
    if (!tied_) {
      // As FlsParameterVector::Map: wl = wu / (1 + exp(-r)); d log wl / dr = 1 - sigmoid(r) = e / (1 + e).
      const double e = std::exp(-shape[pv_.RatioIndex(j)]);
      lower_widths_[u] = upper_widths_[u] / (1.0 + e);
      ratio_slope_[u] = e / (1.0 + e);
    }
  }
  upper_rules_ = consequents;
  lower_rules_ = consequents + (tied_ ? 0 : pv_.ConsequentsPerSide());
}

// value = 1 - d^p and slope = dM/dd = -p d^(p - 1) (0 at d == 0, where the definition takes the derivative as 0).
void FlsShapeGradient::Memberships(Side* side, const double* const* powers,
                                   const std::vector<double>& exponents) {
  for (int s = 0; s < side->total; ++s) {
    const double d = side->d[static_cast<size_t>(s)];
    for (int q = 0; q < nr_; ++q) {
      const double pw = powers[q][s];
      const size_t k = static_cast<size_t>(s * nr_ + q);
      side->value[k] = 1.0 - pw;
      side->slope[k] = d > 0.0 ? -exponents[static_cast<size_t>(q)] * pw / d : 0.0;
    }
  }
  for (int i = 0; i < n_; ++i) {
    const int begin = side->first[static_cast<size_t>(i)], end = begin + side->count[static_cast<size_t>(i)];
    for (int q = 0; q < nr_; ++q) {
      double sum = 0.0;
      for (int s = begin; s < end; ++s) sum += side->value[static_cast<size_t>(s * nr_ + q)];
      side->sum[static_cast<size_t>(i * nr_ + q)] = sum;
    }
  }
  // Products of the input sums, all and all-but-one (prefix x suffix: no division by a tiny sum).
  const double* sum = side->sum.data();
  double* pre = prefix_.data();
  double* suf = suffix_.data();
  for (int q = 0; q < nr_; ++q) {
    pre[0] = 1.0;
    for (int i = 0; i < n_; ++i) pre[i + 1] = pre[i] * sum[i * nr_ + q];
    suf[n_] = 1.0;
    for (int i = n_ - 1; i >= 0; --i) suf[i] = suf[i + 1] * sum[i * nr_ + q];
    for (int i = 0; i < n_; ++i) side->others[static_cast<size_t>(i * nr_ + q)] = pre[i] * suf[i + 1];
    side->product[static_cast<size_t>(q)] = pre[n_];
  }
}

// N_q and P_ijq over every rule the side's active MFs span: an odometer over the slots of inputs 0..n-2
// with the last input's slots innermost (as the evaluator), so the products of the leading memberships are
// formed once per combination, not once per rule.
void FlsShapeGradient::Accumulate(Side* side, const double* rules) {
  const std::vector<int>& stride = pv_.layout().rule_stride;
  const int last = n_ - 1;
  const int last_first = side->first[static_cast<size_t>(last)];
  const int last_end = last_first + side->count[static_cast<size_t>(last)];
  const int* local = side->local.data();
  const double* value = side->value.data();
  double* partial = side->partial.data();
  double* pre = prefix_.data();
  int* slot = slot_.data();
  std::fill(side->numerator.begin(), side->numerator.end(), 0.0);
  std::fill(side->partial.begin(), side->partial.begin() + side->total * nr_, 0.0);
  std::fill(odometer_.begin(), odometer_.end(), 0);
  while (true) {
    int base = 0;
    for (int i = 0; i < last; ++i) {
      const int s = side->first[static_cast<size_t>(i)] + odometer_[static_cast<size_t>(i)];
      slot[i] = s;
      base += local[s] * stride[static_cast<size_t>(i)];
    }
    for (int q = 0; q < nr_; ++q) {
      pre[0] = 1.0;  // pre[i] = prod_{k < i} M_k over the leading inputs
      for (int i = 0; i < last; ++i) pre[i + 1] = pre[i] * value[slot[i] * nr_ + q];
      const double lead = pre[last];
      double t = 0.0;  // sum over the last input's slots of M * w
      for (int s = last_first; s < last_end; ++s) {
        const double w = rules[base + local[s]];
        t += value[s * nr_ + q] * w;
        partial[s * nr_ + q] += lead * w;
      }
      side->numerator[static_cast<size_t>(q)] += lead * t;
      double suffix = t;  // prod_{i < k < last} M_k * t
      for (int i = last - 1; i >= 0; --i) {
        const int s = slot[i];
        partial[s * nr_ + q] += pre[i] * suffix;
        suffix *= value[s * nr_ + q];
      }
    }
    int i = last - 1;
    while (i >= 0 && ++odometer_[static_cast<size_t>(i)] == side->count[static_cast<size_t>(i)]) {
      odometer_[static_cast<size_t>(i)] = 0;
      --i;
    }
    if (i < 0) return;
  }
}

double FlsShapeGradient::Compute(const double* x, double* row, std::vector<int>* ids) {
  const FlsLayout& layout = pv_.layout();
  ids->clear();
  int nu = 0, nl = 0;
  bool any_empty = n_ == 0, lower_empty = false;
  for (int i = 0; i < n_; ++i) {
    if (!(x[i] == x[i])) {
      ids->clear();
      return std::numeric_limits<double>::quiet_NaN();
    }
    const int off = layout.mf_offset[static_cast<size_t>(i)], count = layout.mfs[static_cast<size_t>(i)];
    const double* c = centres_.data() + off;
    // Clamp as the evaluator does (first strict minimum / maximum).
    int j_lo = 0, j_hi = 0;
    for (int j = 1; j < count; ++j) {
      j_lo = c[j] < c[j_lo] ? j : j_lo;
      j_hi = c[j_hi] < c[j] ? j : j_hi;
    }
    double xi = x[i];
    clamp_[static_cast<size_t>(i)] = -1;
    if (xi < c[j_lo]) {
      xi = c[j_lo];
      clamp_[static_cast<size_t>(i)] = off + j_lo;
    } else if (c[j_hi] < xi) {
      xi = c[j_hi];
      clamp_[static_cast<size_t>(i)] = off + j_hi;
    }
    upper_.first[static_cast<size_t>(i)] = nu;
    lower_.first[static_cast<size_t>(i)] = nl;
    for (int j = 0; j < count; ++j) {
      const int mf = off + j;
      const double diff = xi - c[j];
      const double dist = std::abs(diff), sign = diff > 0.0 ? 1.0 : (diff < 0.0 ? -1.0 : 0.0);
      const double du = dist / upper_widths_[static_cast<size_t>(mf)];
      if (!(du < 1.0)) continue;  // lower support is inside the upper one
      upper_.mf[static_cast<size_t>(nu)] = mf;
      upper_.local[static_cast<size_t>(nu)] = j;
      upper_.d[static_cast<size_t>(nu)] = du;
      upper_.sign[static_cast<size_t>(nu)] = sign;
      ++nu;
      ids->push_back(pv_.CentreIndex(mf));
      ids->push_back(pv_.LogWidthIndex(mf));
      if (!tied_) ids->push_back(pv_.RatioIndex(mf));
      if (tied_) continue;
      const double dl = dist / lower_widths_[static_cast<size_t>(mf)];
      if (dl < 1.0) {
        lower_.mf[static_cast<size_t>(nl)] = mf;
        lower_.local[static_cast<size_t>(nl)] = j;
        lower_.d[static_cast<size_t>(nl)] = dl;
        lower_.sign[static_cast<size_t>(nl)] = sign;
        ++nl;
      }
    }
    upper_.count[static_cast<size_t>(i)] = nu - upper_.first[static_cast<size_t>(i)];
    lower_.count[static_cast<size_t>(i)] = nl - lower_.first[static_cast<size_t>(i)];
    any_empty = any_empty || upper_.count[static_cast<size_t>(i)] == 0;
    lower_empty = lower_empty || lower_.count[static_cast<size_t>(i)] == 0;
  }
  upper_.total = nu;
  lower_.total = nl;
  for (int id : *ids) row[id] = 0.0;
  if (any_empty) return 0.0;  // zero denominator: y = 0 with zero derivatives, as the evaluator
  const bool use_lower = !tied_ && !lower_empty;  // else every lower firing is 0, and so are its derivatives

  // Powers d^p of both sides in one batch (the layout's plans; levels {1}: d itself).
  {
    UnitPowerJob<double> jobs[2];
    int num_jobs = 0;
    if (!layout.upper_powers.IsIdentity()) {
      jobs[num_jobs++] = {&layout.upper_powers, upper_.d.data(), nu, upper_rows_.data()};
    }
    if (use_lower && !layout.lower_powers.IsIdentity()) {
      jobs[num_jobs++] = {&layout.lower_powers, lower_.d.data(), nl, lower_rows_.data()};
    }
    if (num_jobs > 0) UnitPowers<double, VectorBatchMath>(jobs, num_jobs, power_scratch_.data());
    if (layout.upper_powers.IsIdentity()) upper_rows_[0] = upper_.d.data();
    if (layout.lower_powers.IsIdentity()) lower_rows_[0] = lower_.d.data();
  }
  Memberships(&upper_, upper_rows_.data(), upper_exponents_);
  Accumulate(&upper_, upper_rules_);
  if (use_lower) {
    Memberships(&lower_, lower_rows_.data(), lower_exponents_);
    Accumulate(&lower_, lower_rules_);
  }

  // y = sum_q G_q N_q.
  double y = 0.0;
  for (int q = 0; q < nr_; ++q) {
    const size_t uq = static_cast<size_t>(q);
    double denominator = upper_.product[uq], numerator = upper_.numerator[uq];
    if (use_lower) {
      denominator += lower_.product[uq];
      numerator += lower_.numerator[uq];
    }
    if (denominator == 0.0) {  // only by underflow; that level contributes 0 (as the evaluator)
      gain_[uq] = 0.0;
      ratio_[uq] = 0.0;
      continue;
    }
    gain_[uq] = layout.level_weight[uq] / denominator;
    y += gain_[uq] * numerator;
    ratio_[uq] = numerator / denominator;
  }

  // dy/dd per slot, then the chain to c, s, r (and to the centre a clamped input sits on).
  auto chain = [&](const Side& side, bool lower) {
    for (int i = 0; i < n_; ++i) {
      const int begin = side.first[static_cast<size_t>(i)], end = begin + side.count[static_cast<size_t>(i)];
      const int clamp = clamp_[static_cast<size_t>(i)];
      for (int s = begin; s < end; ++s) {
        const double d = side.d[static_cast<size_t>(s)];
        if (!(d > 0.0)) continue;  // at a centre: zero derivative (the definition's convention)
        double g = 0.0;
        for (int q = 0; q < nr_; ++q) {
          const size_t k = static_cast<size_t>(s * nr_ + q), iq = static_cast<size_t>(i * nr_ + q);
          g += gain_[static_cast<size_t>(q)] * (side.partial[k] - ratio_[static_cast<size_t>(q)] * side.others[iq]) *
               side.slope[k];
        }
        const int mf = side.mf[static_cast<size_t>(s)];
        const double width = lower ? lower_widths_[static_cast<size_t>(mf)] : upper_widths_[static_cast<size_t>(mf)];
        const double dc = g * side.sign[static_cast<size_t>(s)] / width;  // dy / d x_c through this MF
        row[pv_.CentreIndex(mf)] -= dc;
        if (clamp >= 0) row[pv_.CentreIndex(clamp)] += dc;
        row[pv_.LogWidthIndex(mf)] -= g * d;
        if (lower) row[pv_.RatioIndex(mf)] -= g * d * ratio_slope_[static_cast<size_t>(mf)];
      }
    }
  };
  chain(upper_, false);
  if (use_lower) chain(lower_, true);
  return y;
}

}  // namespace t3tune
