// Shared by the fuzz targets: a private temp folder for inputs that must be files, and
// MuJoCo error handlers that throw instead of exiting.
#ifndef QUADSIM_FUZZ_FUZZ_UTIL_H_
#define QUADSIM_FUZZ_FUZZ_UTIL_H_

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

namespace quadsim::fuzz {

// A folder for this process under $TMPDIR (or /tmp), removed at exit. The path lives on the
// heap for the whole process: the exit handler runs after static destructors.
inline const std::string& TempFolder() {
  static const std::string* dir = [] {
    const char* base = std::getenv("TMPDIR");
    auto* d = new std::string(std::string(base != nullptr ? base : "/tmp") + "/quadsim_fuzz_" +
                              std::to_string(::getpid()));
    std::filesystem::create_directories(*d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(TempFolder(), ec);
    });
    return d;
  }();
  return *dir;
}

// Writes `data` to `name` in the temp folder and returns its path.
inline std::string WriteTemp(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = TempFolder() + "/" + name;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

struct MujocoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// MuJoCo's default error handler exits the process: a fuzzer would count that as a crash of
// quadsim. Throw instead (quadsim's own loader installs an equivalent handler while it runs).
inline void InstallMujocoHandlers() {
  mju_user_error = [](const char* msg) { throw MujocoError(msg); };
  mju_user_warning = [](const char*) {};
}

}  // namespace quadsim::fuzz

#endif  // QUADSIM_FUZZ_FUZZ_UTIL_H_
