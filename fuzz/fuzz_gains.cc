// libFuzzer target: the gains file reader (ParseGains, apps/io/input_reader.h), then the
// validation the scenario reader applies. Any input must give gains or InputError.
#include <cstdint>
#include <string>

#include "apps/io/input_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    quadsim::Gains g = quadsim::ParseGains(text, "fuzz.gains.yaml", quadsim::ControlLaw::kBsmc);
    (void)g.Validate();
  } catch (const quadsim::InputError&) {
  }
  return 0;
}
