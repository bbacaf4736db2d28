// libFuzzer target: the study readers, sweep (ParseSweepSpec) and tune (ParseTuneSpec). The
// first byte picks the reader (even: sweep, odd: tune); the rest is the study file. Any input
// must parse or be refused with InputError.
#include <cstdint>
#include <string>

#include "apps/study/study_sweep.h"
#include "apps/study/study_tune.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  quadsim::fuzz::InstallMujocoHandlers();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string dir = std::string(QUADSIM_SOURCE_DIR) + "/apps/studies";
  try {
    if (data[0] % 2 == 0) {
      quadsim::ParseSweepSpec(text, "fuzz.yaml", dir, {});
    } else {
      quadsim::ParseTuneSpec(text, "fuzz.yaml", dir, {});
    }
  } catch (const quadsim::InputError&) {
  }
  return 0;
}
