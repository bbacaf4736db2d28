#include "apps/io/data_dir.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <system_error>

// The installed data folder relative to the installed executable's folder (from the install
// directories chosen at configure time; a relative path, never a machine's absolute path).
#ifndef QUADSIM_RELATIVE_DATA_DIR
#define QUADSIM_RELATIVE_DATA_DIR "../share/quadsim"
#endif

namespace quadsim {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSourceDirFile = "quadsim-source-dir";

std::string WithoutTrailingSlash(std::string s) {
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

bool IsDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// First line of `p`, or "" when it cannot be read.
std::string FirstLine(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  if (!in || !std::getline(in, line)) return "";
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

}  // namespace

std::string FindDataDir(const char* env, const std::string& exe) {
  if (env != nullptr && *env != '\0') return WithoutTrailingSlash(env);
  const fs::path exe_dir = fs::path(exe).parent_path();
  const fs::path installed = (exe_dir / QUADSIM_RELATIVE_DATA_DIR).lexically_normal();
  if (!exe.empty() && IsDir(installed / "models")) {
    return WithoutTrailingSlash(installed.string());
  }
  if (!exe.empty()) {
    for (fs::path p = exe_dir; !p.empty(); p = p.parent_path()) {
      std::error_code ec;
      if (fs::is_regular_file(p / kSourceDirFile, ec)) {
        const std::string source = FirstLine(p / kSourceDirFile);
        if (!source.empty()) return WithoutTrailingSlash(source);
      }
      if (p == p.root_path()) break;
    }
  }
  return WithoutTrailingSlash(installed.string());
}

const std::string& DataDir() {
  static const std::string dir = [] {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return FindDataDir(std::getenv("QUADSIM_DATA_DIR"), ec ? std::string() : exe.string());
  }();
  return dir;
}

}  // namespace quadsim
