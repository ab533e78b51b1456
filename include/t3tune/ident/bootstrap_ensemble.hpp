// An ensemble of models identified on bootstrap resamples of a log's time blocks, for tuning that is robust
// to model error (the ensemble's spread stands in for the identification's uncertainty).
//
//   BootstrapOptions b;  b.num_models = 20;  b.seed = 1;  b.num_threads = 2;
//   BootstrapResult r = BootstrapEnsemble(data, identify_options, b);   // throws InputError for bad input
//   WriteBootstrapEnsemble("ens/index.json", r);   // ens/index.model_000.json ... + the index
//
// Resample k: the log's B blocks of options.split.block_seconds (block = floor((t - t_0) / block)) drawn
// B times with replacement by std::mt19937_64 seeded with (seed, k) (its own engine per model, so the
// draws do not depend on the thread count); the drawn blocks' samples, concatenated in draw order, are
// the training samples, the blocks never drawn (about 37 %) the validation samples of that fit. Each model
// is fitted by FitIdentData single-threaded; OpenMP runs the models in parallel and stores them by index:
// the same bytes for any thread count.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "t3tune/fuzzy/fls_model.hpp"
#include "t3tune/ident/ident_data.hpp"
#include "t3tune/ident/identify.hpp"

namespace t3tune {

struct BootstrapOptions {
  int num_models = 20;   // >= 1
  std::uint64_t seed = 1;
  int num_threads = 1;
  bool IsValid(std::string* why) const;
};

struct BootstrapResult {
  std::vector<FlsModel> models;
  std::vector<IdentifySummary> summaries;
  std::vector<std::vector<int>> drawn_blocks;  // per model, the block indices drawn (0-based, in draw order)
  int num_blocks = 0;
  std::uint64_t seed = 0;
};

// The resample of `data` drawing `blocks` (indices into the data's blocks, in order).
IdentData ResampleBlocks(const IdentData& data, double block_seconds, const std::vector<int>& blocks);

// Throws InputError (one line naming data.source) for invalid options, or fewer than 2 blocks.
BootstrapResult BootstrapEnsemble(const IdentData& data, const IdentifyOptions& options, const BootstrapOptions& b);

// Writes each model next to the index (INDEX_STEM.model_NNN.json) and then the index JSON:
// {"format": "t3ens/1", "seed": S, "blocks": B, "models": [{"file": "...", "validation_rmse": ...,
//  "drawn_blocks": [...]}, ...]} (file names relative to the index's directory).
void WriteBootstrapEnsemble(const std::string& index_path, const BootstrapResult& r);

}  // namespace t3tune
