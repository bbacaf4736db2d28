#include "apps/cli/out_dir.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <system_error>

#include "apps/cli/guard.h"
#include "apps/io/input_error.h"
#include "apps/io/outputs.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

constexpr const char* kManifest = ".quadsim-outputs";
constexpr const char* kStaging = ".quadsim-partial.";

// A manifest entry is a plain name in the folder: no separator, not "." or "..".
bool PlainName(const std::string& n) {
  return !n.empty() && n != "." && n != ".." && n.find('/') == std::string::npos;
}

// The pid in a staging folder's name ".quadsim-partial.<pid>.<n>", or 0.
long StagingPid(const std::string& name) {
  if (name.rfind(kStaging, 0) != 0) return 0;
  const std::string rest = name.substr(std::string(kStaging).size());
  const std::size_t dot = rest.find('.');
  if (dot == 0 || dot == std::string::npos || dot > 10) return 0;
  for (std::size_t i = 0; i < dot; ++i) {
    if (rest[i] < '0' || rest[i] > '9') return 0;
  }
  return std::atol(rest.substr(0, dot).c_str());
}

// Removes the staging folders left by runs whose process no longer exists (killed with
// SIGKILL, or the machine stopped): kill(pid, 0) says ESRCH. A live process's are kept.
void RemoveStaleStaging(const std::string& dir) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const long pid = StagingPid(e.path().filename().string());
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) stale.push_back(e.path());
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);
}

// The names the manifest of the previous run lists.
std::set<std::string> ManifestNames(const fs::path& manifest) {
  std::set<std::string> names;
  std::ifstream in(manifest);
  for (std::string name; std::getline(in, name);) {
    if (PlainName(name) && name != kManifest) names.insert(name);
  }
  return names;
}

// A final name in the way that the previous run did not write is the user's: refused.
template <class Names>
void RefuseUsersFiles(const std::string& dir, const std::set<std::string>& previous,
                      const Names& names) {
  std::error_code ec;
  for (const std::string& name : names) {
    const fs::path to = fs::path(dir) / name;
    const bool exists = fs::symlink_status(to, ec).type() != fs::file_type::not_found;
    if (previous.count(name) == 0 && exists) {
      throw OutputConflict(to.string() + ": exists and was not written by an earlier quadsim "
                           "run into this folder (not in its " + kManifest + "): quadsim does not "
                           "replace your files; move it or choose another --out");
    }
  }
}

}  // namespace

StagedOutputDir::StagedOutputDir(std::string dir, const std::vector<std::string>& sure_names)
    : dir_(std::move(dir)) {
  created_ = PrepareOutputDir(dir_);
  // the files the command writes in any case: refused now rather than after the work
  RefuseUsersFiles(dir_, ManifestNames(fs::path(dir_) / kManifest), sure_names);
  RemoveStaleStaging(dir_);
  static std::atomic<unsigned> counter{0};
  stage_ = (fs::path(dir_) / (std::string(kStaging) + std::to_string(::getpid()) + "." +
                              std::to_string(counter++)))
               .string();
  std::error_code ec;
  fs::remove_all(stage_, ec);
  if (!fs::create_directory(stage_, ec) || ec) {
    if (created_) fs::remove(dir_, ec);
    throw OutputError(dir_ + ": cannot create a folder in the output folder: " + ec.message());
  }
  guard_slot_ = GuardStaging(stage_, created_ ? dir_ : std::string());
}

StagedOutputDir::~StagedOutputDir() {
  UnguardStaging(guard_slot_);
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(stage_, ec);
  if (created_ && fs::is_empty(dir_, ec)) fs::remove(dir_, ec);
}

std::string StagedOutputDir::Final(const std::string& staged_path) const {
  if (staged_path.rfind(stage_ + "/", 0) != 0) return staged_path;
  return (fs::path(dir_) / staged_path.substr(stage_.size() + 1)).string();
}

std::string StagedOutputDir::FailureLine(const std::string& what) const {
  std::string text = what;
  const std::string staged = stage_ + "/";
  const std::string final_dir = (fs::path(dir_) / "").string();
  for (std::size_t at = text.find(staged); at != std::string::npos;
       at = text.find(staged, at + final_dir.size())) {
    text.replace(at, staged.size(), final_dir);
  }
  return "quadsim: " + EscapeControl(text) + "; partial outputs removed";
}

void StagedOutputDir::Commit() {
  std::error_code ec;
  // 1. What the previous run wrote (only the names it listed, never the user's own files).
  const fs::path manifest = fs::path(dir_) / kManifest;
  const std::set<std::string> previous = ManifestNames(manifest);
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(stage_, ec)) names.insert(e.path().filename());
  if (ec) throw OutputError(stage_ + ": cannot list the staged outputs: " + ec.message());
  // A user's file in the way: refused before anything is removed or moved.
  RefuseUsersFiles(dir_, previous, names);
  for (const std::string& name : previous) fs::remove_all(fs::path(dir_) / name, ec);
  // 2. The new files, by rename (the staging folder is inside dir: the same file system; no
  // name is in the way any more: the previous run's are gone and none is the user's).
  for (const std::string& name : names) {
    const fs::path to = fs::path(dir_) / name;
    fs::rename(fs::path(stage_) / name, to, ec);
    if (ec) throw OutputError(to.string() + ": cannot move the output into place: " + ec.message());
  }
  fs::remove_all(stage_, ec);
  // 3. The manifest of this run.
  std::string list;
  for (const std::string& name : names) list += name + '\n';
  WriteFileAtomic(manifest.string(), list);
  committed_ = true;
}

}  // namespace quadsim
