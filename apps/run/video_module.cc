#include "apps/run/video_module.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

#ifndef QUADSIM_RELATIVE_MODULE_DIR
#define QUADSIM_RELATIVE_MODULE_DIR "../lib/quadsim"
#endif

namespace quadsim {
namespace {

namespace fs = std::filesystem;

struct Loaded {
  VideoSessionCreateFn create = nullptr;
  std::string error;  // why create is null
};

Loaded Load() {
  Loaded out;
  std::vector<std::string> candidates;
  const char* env = std::getenv("QUADSIM_VIDEO_MODULE");
  if (env != nullptr && *env != '\0') {
    candidates.push_back(env);
  } else {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      const fs::path dir = exe.parent_path();
      candidates.push_back(
          (dir / QUADSIM_RELATIVE_MODULE_DIR / kVideoModuleFile).lexically_normal().string());
      candidates.push_back((dir / kVideoModuleFile).string());
    }
  }
  std::string looked;
  for (const std::string& path : candidates) {
    looked += (looked.empty() ? "" : ", ") + path;
    std::error_code ec;
    if (!fs::exists(path, ec)) continue;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      out.error = "the video module " + path + " cannot be loaded: " + (why ? why : "?");
      return out;
    }
    void* sym = dlsym(handle, kVideoModuleEntry);
    if (sym == nullptr) {
      out.error = "the video module " + path + " has no " + kVideoModuleEntry;
      return out;
    }
    out.create = reinterpret_cast<VideoSessionCreateFn>(sym);
    return out;
  }
  out.error = std::string("a video needs the module ") + kVideoModuleFile +
              ", which was not found (looked for " + looked +
              "; set QUADSIM_VIDEO_MODULE to its path, or run with --no-video)";
  return out;
}

}  // namespace

std::unique_ptr<VideoSession> OpenVideoSession(const mjModel* m,
                                               const VideoSessionConfig& config) {
  static std::once_flag once;
  static Loaded loaded;
  std::call_once(once, [] { loaded = Load(); });
  if (loaded.create == nullptr) throw VideoModuleError(loaded.error);
  std::string error;
  VideoSession* session = loaded.create(kVideoModuleAbi, m, config, &error);
  if (session == nullptr) {
    if (error.find("built for another quadsim") != std::string::npos) {
      throw VideoModuleError(error);
    }
    throw std::runtime_error(error);
  }
  return std::unique_ptr<VideoSession>(session);
}

}  // namespace quadsim
