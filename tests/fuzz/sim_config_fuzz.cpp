// Simulation config reader (ParseSimConfig, docs/simulator.md). Relative paths in the config (an estimator
// model) resolve against the committed test configs.
#include "fuzz_support.hpp"
#include "t3tune/io/sim_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace t3tune;
  fuzz::ExpectInputErrorOnly("sim_config", [&] {
    const SimConfig config = ParseSimConfig(fuzz::Text(data, size), "config.yaml", T3TUNE_FUZZ_CONFIG_DIR);
    ScenarioToJson(config.scenario).dump();  // what summary.json records
    ControllerConfigToJson(config.controller).dump();
  });
  return 0;
}
