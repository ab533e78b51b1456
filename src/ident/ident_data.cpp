#include "t3tune/ident/ident_data.hpp"

#include <algorithm>
#include <cmath>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/dynamics/reference.hpp"

namespace t3tune {

bool IdentSplitOptions::IsValid(std::string* why) const {
  if (!(block_seconds > 0.0) || !std::isfinite(block_seconds)) {
    if (why != nullptr) *why = "IdentSplitOptions::block_seconds = " + FormatDouble(block_seconds) + "; must be > 0";
    return false;
  }
  if (validation_every < 0 || validation_every == 1) {
    if (why != nullptr) {
      *why = "IdentSplitOptions::validation_every = " + std::to_string(validation_every) + "; must be 0 or >= 2";
    }
    return false;
  }
  return true;
}

int IdentData::StateInput() const {
  for (int i = 0; i < NumInputs(); ++i) {
    if (input_names[static_cast<size_t>(i)] == "z3") return i;
  }
  return -1;
}

void IdentData::Finalise() {
  const int n = NumInputs(), count = NumSamples();
  columns.assign(static_cast<size_t>(n), std::vector<double>(static_cast<size_t>(count)));
  for (int s = 0; s < count; ++s) {
    for (int i = 0; i < n; ++i) columns[static_cast<size_t>(i)][static_cast<size_t>(s)] = x[static_cast<size_t>(s * n + i)];
  }
  if (runs.empty() && count > 0) {
    int begin = 0;
    for (int s = 1; s <= count; ++s) {
      if (s == count || validation[static_cast<size_t>(s)] != validation[static_cast<size_t>(begin)]) {
        runs.push_back({begin, s, validation[static_cast<size_t>(begin)] != 0});
        begin = s;
      }
    }
  }
  if (num_segments == 0) num_segments = 1;
}

DifferentiatorWindowChoice ChooseDifferentiatorWindow(const IdentLog& log, int degree,
                                                      const std::vector<double>& candidates, IdentFrame frame) {
  if (candidates.empty()) throw InputError(log.source + ": no differentiator half-window candidates");
  const std::vector<double>& t = log.Time();
  const std::vector<double>& x = log.Column(frame == IdentFrame::kError ? "e3" : "z3");
  DifferentiatorWindowChoice c;
  c.candidates = candidates;
  for (double h : candidates) {
    SmoothingDifferentiatorOptions o;
    o.degree = degree;
    o.half_window_steps = h;
    std::string why;
    if (!o.IsValid(&why)) throw InputError(log.source + ": " + why);
    double residual = 0.0, leverage = 0.0;
    long count = 0;
    for (const IdentSegment& seg : log.segments) {
      if (seg.NumRows() < degree + 2) continue;
      const size_t b = static_cast<size_t>(seg.begin);
      const SmoothedSignal s = SmoothDifferentiate(&t[b], &x[b], seg.NumRows(), log.median_step, o);
      for (int k = 0; k < seg.NumRows(); ++k) {
        const double r = x[b + static_cast<size_t>(k)] - s.value[static_cast<size_t>(k)];
        residual += r * r;
        leverage += s.leverage[static_cast<size_t>(k)];
        ++count;
      }
    }
    if (count == 0) throw InputError(log.source + ": no segment long enough to differentiate");
    const double denominator = 1.0 - leverage / static_cast<double>(count);
    c.gcv.push_back(residual / static_cast<double>(count) / (denominator * denominator));
  }
  c.chosen = candidates[static_cast<size_t>(std::min_element(c.gcv.begin(), c.gcv.end()) - c.gcv.begin())];
  return c;
}

IdentData PrepareIdentData(const IdentLog& log, const std::vector<std::string>& inputs,
                           const SmoothingDifferentiatorOptions& differentiator, const IdentSplitOptions& split,
                           IdentFrame frame) {
  std::string why;
  if (!differentiator.IsValid(&why)) throw InputError(log.source + ": " + why);
  if (!split.IsValid(&why)) throw InputError(log.source + ": " + why);
  if (inputs.empty()) throw InputError(log.source + ": no model inputs given");
  log.CheckInputNames(inputs);
  IdentData d;
  d.source = log.source;
  d.input_names = inputs;
  const std::vector<double>& t = log.Time();
  const std::vector<double>& z2 = log.Column("z2");
  const bool error_frame = frame == IdentFrame::kError;
  const std::vector<double>& z3 = log.Column("z3");
  // The differentiated state: z3 (plant frame) or e3 (error frame), with e2 for the error frame's known part.
  const std::vector<double>& state = error_frame ? log.Column("e3") : z3;
  const std::vector<double>* e2 = error_frame ? &log.Column("e2") : nullptr;
  const std::vector<double>& u1 = log.Column("u1");
  std::vector<const std::vector<double>*> cols;
  for (const std::string& name : inputs) cols.push_back(&log.Column(name));
  const std::vector<double>* truth = log.HasColumn(kTruthColumn) ? &log.Column(kTruthColumn) : nullptr;
  const double t0 = t.front();
  for (const IdentSegment& seg : log.segments) {
    if (seg.NumRows() < differentiator.degree + 2) continue;
    const SmoothedSignal z3s =
        SmoothDifferentiate(&t[static_cast<size_t>(seg.begin)], &state[static_cast<size_t>(seg.begin)], seg.NumRows(),
                            log.median_step, differentiator);
    ++d.num_segments;
    long last_block = -1;
    for (int r = seg.begin; r < seg.end; ++r) {
      const size_t k = static_cast<size_t>(r), local = static_cast<size_t>(r - seg.begin);
      const long block = static_cast<long>(std::floor((t[k] - t0) / split.block_seconds));
      const bool val = split.validation_every >= 2 && block % split.validation_every == split.validation_every - 1;
      const int sample = d.NumSamples();
      if (block != last_block) {
        d.runs.push_back({sample, sample, val});
        last_block = block;
      }
      d.runs.back().end = sample + 1;
      for (const auto* c : cols) d.x.push_back((*c)[k]);
      if (error_frame) {
        const double u1d = CaseStudyReference::U1d(t[k]);
        d.y.push_back(z3s.derivative[local] - (*e2)[k] * u1d - z2[k] * (u1[k] - u1d));
      } else {
        d.y.push_back(z3s.derivative[local] - z2[k] * u1[k]);
      }
      if (truth != nullptr) d.truth.push_back((*truth)[k]);
      d.t.push_back(t[k]);
      d.z3.push_back(z3[k]);
      d.z3_smooth.push_back(z3s.value[local]);
      d.z2.push_back(z2[k]);
      d.u1.push_back(u1[k]);
      d.validation.push_back(val ? 1 : 0);
    }
  }
  if (d.NumSamples() == 0) throw InputError(log.source + ": no segment long enough to differentiate");
  d.Finalise();
  return d;
}

}  // namespace t3tune
