// Tuned file reader (`tune`'s tuned.json as read by `simulate --params` / `export --params`:
// ReadParameterOrTunedFile, which dispatches on "format" to the tuned or the parameter-file reader).
#include "fuzz_support.hpp"
#include "t3tune/deploy/parameter_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace t3tune;
  fuzz::ExpectInputErrorOnly("tuned_file", [&] {
    const ParameterFile pf = ReadParameterOrTunedFile(fuzz::WriteMemoryFile(data, size));
    ParameterFileToJson(pf).dump();  // what `export --params` writes next to the C
  });
  return 0;
}
