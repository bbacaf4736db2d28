// Small helpers shared by the test binaries (header-only; tests/ is on the include path).
#ifndef QUADSIM_TESTS_TEST_UTIL_H_
#define QUADSIM_TESTS_TEST_UTIL_H_

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace quadsim::testing_util {

// A fresh folder under the system temp dir, unique per process and instance, removed (with
// everything in it) when the object goes out of scope.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "quadsim_test") {
    dir_ = std::filesystem::temp_directory_path() /
           (prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(n_++));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  // Writes `text` to `name` (creating subfolders) and returns its path.
  std::string Write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = dir_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  // The path of `name` inside the folder (not created).
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  // The folder itself.
  std::string path() const { return dir_.string(); }

 private:
  static inline int n_ = 0;
  std::filesystem::path dir_;
};

// The quadsim program of this build, run as a user would (test_cli, test_bad_input).
inline const std::string kBinary = std::string(QUADSIM_BINARY_DIR) + "/apps/quadsim";

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs a shell command line and captures what it prints (the caller redirects stderr and
// stdin); exit_code -1 when it did not exit normally.
inline Result Shell(const std::string& cmd) {
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Runs `quadsim ARGS` in `cwd` (arguments already shell-quoted), stdout and stderr captured
// together, no standard input, killed after 60 s so that a hang fails the test instead of
// blocking the suite. No progress lines (QUADSIM_PROGRESS_EVERY far beyond the 60 s): off a
// terminal one comes every 5 s of wall time, which a slow or sanitized build can reach, and a
// test counting the lines said would then fail by the machine's speed.
inline Result Quadsim(const std::string& args, const std::string& cwd = ".") {
  return Shell("cd '" + cwd + "' && QUADSIM_PROGRESS_EVERY=99999 timeout -s KILL 60 '" +
               kBinary + "' " + args + " 2>&1 </dev/null");
}

// Single-quotes a path for the shell.
inline std::string Q(const std::string& s) { return "'" + s + "'"; }

}  // namespace quadsim::testing_util

#endif  // QUADSIM_TESTS_TEST_UTIL_H_
