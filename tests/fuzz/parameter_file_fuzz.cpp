// Parameter file reader (ReadParameterFile, docs/formats.md#parameter-file). An accepted file must write back
// and read back to the same parameters (load(save(p)) == p).
#include <string>

#include "fuzz_support.hpp"
#include "t3tune/deploy/parameter_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace t3tune;
  fuzz::ExpectInputErrorOnly("parameter_file", [&] {
    const ParameterFile pf = ReadParameterFile(fuzz::WriteMemoryFile(data, size));
    std::string difference;
    if (!SameParameterFile(ParameterFileFromJson(ParameterFileToJson(pf), "written"), pf, &difference)) {
      fuzz::Finding("parameter_file", ("does not read back: " + difference).c_str());
    }
  });
  return 0;
}
