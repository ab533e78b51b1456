// Tuning spec reader (ParseTuningSpec, docs/tuning.md). `config:` resolves against the committed test specs.
#include "fuzz_support.hpp"
#include "t3tune/tune/tuning_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace t3tune;
  fuzz::ExpectInputErrorOnly("tuning_spec", [&] {
    const TuningSpec spec = ParseTuningSpec(fuzz::Text(data, size), "spec.yaml", T3TUNE_FUZZ_SPEC_DIR);
    TuningSpecToJson(spec).dump();  // the checkpoint's problem fingerprint
  });
  return 0;
}
