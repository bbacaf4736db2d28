#include "apps/cli/out_dir.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <system_error>

#include "apps/io/outputs.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

constexpr const char* kManifest = ".quadsim-outputs";

// A manifest entry is a plain name in the folder: no separator, not "." or "..".
bool PlainName(const std::string& n) {
  return !n.empty() && n != "." && n != ".." && n.find('/') == std::string::npos;
}

}  // namespace

StagedOutputDir::StagedOutputDir(std::string dir) : dir_(std::move(dir)) {
  created_ = PrepareOutputDir(dir_);
  static std::atomic<unsigned> counter{0};
  stage_ = (fs::path(dir_) / (".quadsim-partial." + std::to_string(::getpid()) + "." +
                              std::to_string(counter++)))
               .string();
  std::error_code ec;
  fs::remove_all(stage_, ec);
  if (!fs::create_directory(stage_, ec) || ec) {
    if (created_) fs::remove(dir_, ec);
    throw OutputError(dir_ + ": cannot create a folder in the output folder: " + ec.message());
  }
}

StagedOutputDir::~StagedOutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(stage_, ec);
  if (created_ && fs::is_empty(dir_, ec)) fs::remove(dir_, ec);
}

std::string StagedOutputDir::Final(const std::string& staged_path) const {
  if (staged_path.rfind(stage_ + "/", 0) != 0) return staged_path;
  return (fs::path(dir_) / staged_path.substr(stage_.size() + 1)).string();
}

void StagedOutputDir::Commit() {
  std::error_code ec;
  // 1. What the previous run wrote (only the names it listed, never the user's own files).
  const fs::path manifest = fs::path(dir_) / kManifest;
  {
    std::ifstream in(manifest);
    for (std::string name; std::getline(in, name);) {
      if (PlainName(name) && name != kManifest) fs::remove_all(fs::path(dir_) / name, ec);
    }
  }
  // 2. The new files, by rename (the staging folder is inside dir: the same file system).
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(stage_, ec)) names.insert(e.path().filename());
  if (ec) throw OutputError(stage_ + ": cannot list the staged outputs: " + ec.message());
  for (const std::string& name : names) {
    const fs::path to = fs::path(dir_) / name;
    fs::remove_all(to, ec);
    fs::rename(fs::path(stage_) / name, to, ec);
    if (ec) throw OutputError(to.string() + ": cannot move the output into place: " + ec.message());
  }
  fs::remove_all(stage_, ec);
  // 3. The manifest of this run.
  const std::string tmp = manifest.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    for (const std::string& name : names) out << name << '\n';
    if (!out) throw OutputError(manifest.string() + ": cannot write the output manifest");
  }
  fs::rename(tmp, manifest, ec);
  if (ec) throw OutputError(manifest.string() + ": cannot write the output manifest");
  committed_ = true;
}

}  // namespace quadsim
