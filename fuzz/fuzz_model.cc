// libFuzzer target: model loading through quadsim's validation: the MJCF file check
// (CheckMjcfFiles: includes and asset files) and QuadModel::Load (mj_loadXML and the airframe
// checks), from a temporary file. Any input must load or be refused with an exception.
#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>

#include "apps/io/mjcf_files.h"
#include "fuzz/fuzz_util.h"
#include "plugin/quad_model.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  quadsim::fuzz::InstallMujocoHandlers();
  // The shipped models include scene.xml from their folder: put it beside the input.
  std::filesystem::copy_file(std::string(QUADSIM_SOURCE_DIR) + "/models/scene.xml",
                             quadsim::fuzz::TempFolder() + "/scene.xml",
                             std::filesystem::copy_options::overwrite_existing);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = quadsim::fuzz::WriteTemp("model.xml", data, size);
  if (!quadsim::CheckMjcfFiles(path).empty()) return 0;
  try {
    auto model = quadsim::QuadModel::Load(path);
  } catch (const std::exception&) {
  }
  quadsim::fuzz::InstallMujocoHandlers();
  return 0;
}
