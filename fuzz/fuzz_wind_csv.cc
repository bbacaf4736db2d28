// libFuzzer target: the wind CSV reader (WindConfig::Make with type csv, controller/wind), from
// a temporary file, and a few lookups of the model it builds. Any input must build a model or
// be refused with an error message.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "controller/wind/wind.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  quadsim::WindConfig w;
  w.type = "csv";
  w.csv_path = quadsim::fuzz::WriteTemp("wind.csv", data, size);
  std::string error;
  auto model = w.Make(&error);
  if (model == nullptr) {
    if (error.empty()) std::abort();  // a refusal must say why
    return 0;
  }
  for (double t : {-1.0, 0.0, 0.5, 1.0, 1e3, 1e300}) {
    const Eigen::Vector3d d = model->Accel_W(t, Eigen::Vector3d::Zero());
    if (!d.allFinite()) std::abort();  // rows are finite, so is their interpolation
  }
  (void)model->Describe();
  return 0;
}
