// Model file reader (ReadModelFile, docs/formats.md#model-file). An accepted model must also survive what
// the program does next: write it back (ModelToJson reads back to the same document) and evaluate it.
#include <vector>

#include "fuzz_support.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/io/model_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace t3tune;
  fuzz::ExpectInputErrorOnly("model_json", [&] {
    const FlsModel model = ReadModelFile(fuzz::WriteMemoryFile(data, size));
    const nlohmann::json written = ModelToJson(model);
    if (ModelToJson(ModelFromJson(written, "written")) != written) {
      fuzz::Finding("model_json", "an accepted model does not read back to the same document");
    }
    FlsEvaluator evaluator(model);
    std::vector<double> x;
    for (const FlsInput& in : model.inputs) x.push_back(in.centres.empty() ? 0.0 : in.centres.front());
    evaluator.Evaluate(x.data());
  });
  return 0;
}
