#include "t3tune/ident/bootstrap_ensemble.hpp"

#include <cmath>
#include <cstdio>
#include <random>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/io/model_file.hpp"

namespace t3tune {
namespace {

// Block index of every sample (blocks numbered 0.. in time order, only blocks with samples).
std::vector<int> BlockOfSample(const IdentData& d, double block_seconds, int* num_blocks) {
  std::vector<int> out(static_cast<size_t>(d.NumSamples()));
  long last = 0;
  int index = -1;
  for (int k = 0; k < d.NumSamples(); ++k) {
    const long b = static_cast<long>(std::floor((d.t[static_cast<size_t>(k)] - d.t.front()) / block_seconds));
    if (index < 0 || b != last) {
      ++index;
      last = b;
    }
    out[static_cast<size_t>(k)] = index;
  }
  *num_blocks = index + 1;
  return out;
}

}  // namespace

bool BootstrapOptions::IsValid(std::string* why) const {
  if (num_models < 1) {
    if (why != nullptr) *why = "bootstrap count = " + std::to_string(num_models) + "; must be >= 1";
    return false;
  }
  if (num_threads < 1) {
    if (why != nullptr) *why = "BootstrapOptions::num_threads must be >= 1";
    return false;
  }
  return true;
}

IdentData ResampleBlocks(const IdentData& d, double block_seconds, const std::vector<int>& blocks) {
  int num_blocks = 0;
  const std::vector<int> block = BlockOfSample(d, block_seconds, &num_blocks);
  std::vector<char> drawn(static_cast<size_t>(num_blocks), 0);
  for (int b : blocks) drawn[static_cast<size_t>(b)] = 1;
  IdentData r;
  r.source = d.source;
  r.input_names = d.input_names;
  r.num_segments = d.num_segments;
  const int n = d.NumInputs();
  auto append = [&](int k, bool validation) {
    const size_t s = static_cast<size_t>(k);
    r.x.insert(r.x.end(), d.x.begin() + k * n, d.x.begin() + (k + 1) * n);
    r.y.push_back(d.y[s]);
    if (d.HasTruth()) r.truth.push_back(d.truth[s]);
    r.t.push_back(d.t[s]);
    r.z3.push_back(d.z3[s]);
    r.z3_smooth.push_back(d.z3_smooth[s]);
    r.z2.push_back(d.z2[s]);
    r.u1.push_back(d.u1[s]);
    r.validation.push_back(validation ? 1 : 0);
  };
  // Runs lie inside one block: copy each block's runs with the block's new position.
  auto append_block = [&](int b, bool validation) {
    for (const IdentData::Run& run : d.runs) {
      if (block[static_cast<size_t>(run.begin)] != b) continue;
      const int begin = r.NumSamples();
      for (int k = run.begin; k < run.end; ++k) append(k, validation);
      r.runs.push_back({begin, r.NumSamples(), validation});
    }
  };
  for (int b : blocks) append_block(b, false);
  for (int b = 0; b < num_blocks; ++b) {
    if (!drawn[static_cast<size_t>(b)]) append_block(b, true);
  }
  r.Finalise();
  return r;
}

BootstrapResult BootstrapEnsemble(const IdentData& d, const IdentifyOptions& o, const BootstrapOptions& b) {
  std::string why;
  if (!b.IsValid(&why)) throw InputError(d.source + ": " + why);
  if (!o.IsValid(&why)) throw InputError(d.source + ": " + why);
  BootstrapResult r;
  r.seed = b.seed;
  BlockOfSample(d, o.split.block_seconds, &r.num_blocks);
  if (r.num_blocks < 2) {
    throw InputError(d.source + ": the log has " + std::to_string(r.num_blocks) + " block of " +
                     FormatDouble(o.split.block_seconds) + " s; a bootstrap needs at least 2");
  }
  const size_t count = static_cast<size_t>(b.num_models);
  r.models.resize(count);
  r.summaries.resize(count);
  r.drawn_blocks.resize(count);
  for (size_t k = 0; k < count; ++k) {
    std::seed_seq seq{static_cast<std::uint32_t>(b.seed), static_cast<std::uint32_t>(b.seed >> 32),
                      static_cast<std::uint32_t>(k)};
    std::mt19937_64 engine(seq);
    for (int i = 0; i < r.num_blocks; ++i) {
      r.drawn_blocks[k].push_back(static_cast<int>(engine() % static_cast<std::uint64_t>(r.num_blocks)));
    }
  }
  std::vector<std::string> errors(count);
#pragma omp parallel for schedule(dynamic, 1) num_threads(b.num_threads)
  for (long k = 0; k < static_cast<long>(count); ++k) {
    const size_t i = static_cast<size_t>(k);
    if (IsCancelled(o.cancel)) continue;  // thrown below, once the loop is done
    IdentifyOptions fit = o;
    fit.num_threads = 1;
    try {
      r.models[i] = FitIdentData(ResampleBlocks(d, o.split.block_seconds, r.drawn_blocks[i]), fit, &r.summaries[i]);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  }
  ThrowIfCancelled(o.cancel, "identify");
  for (const std::string& e : errors) {
    if (!e.empty()) throw InputError(e);
  }
  return r;
}

void WriteBootstrapEnsemble(const std::string& index_path, const BootstrapResult& r) {
  const size_t slash = index_path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : index_path.substr(0, slash + 1);
  std::string stem = slash == std::string::npos ? index_path : index_path.substr(slash + 1);
  if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".json") == 0) stem.resize(stem.size() - 5);
  nlohmann::json index = {{"format", "t3ens/1"}, {"seed", r.seed}, {"blocks", r.num_blocks}};
  index["models"] = nlohmann::json::array();
  for (size_t k = 0; k < r.models.size(); ++k) {
    char name[48];
    std::snprintf(name, sizeof name, ".model_%03zu.json", k);
    const std::string file = stem + name;
    WriteModelFile(dir + file, r.models[k]);
    const double v = r.summaries[k].validation_rmse;
    index["models"].push_back({{"file", file},
                               {"validation_rmse", std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr)},
                               {"drawn_blocks", r.drawn_blocks[k]}});
  }
  WriteJsonFileAtomic(index_path, index);
}

}  // namespace t3tune
