// libFuzzer target: the scenario reader (ParseScenario, apps/io/scenario.h). Any input must
// parse or be refused with InputError; nothing else may escape, crash or hang.
#include <cstdint>
#include <string>

#include "apps/io/scenario.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  quadsim::fuzz::InstallMujocoHandlers();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // Relative paths resolve against the shipped scenarios, so `gains: ../gains/smc.yaml` and
    // `model: ../../models/quadrotor.xml` reach the readers behind them.
    quadsim::ParseScenario(text, "fuzz.yaml", std::string(QUADSIM_SOURCE_DIR) + "/apps/scenarios");
  } catch (const quadsim::InputError&) {
  }
  return 0;
}
