// How the commands talk on stderr (docs/contracts.md, "What the commands print"), the same for
// run, sweep, compare and tune, whether stderr is a terminal or a pipe (CI, nohup, | tee,
// subprocess):
//   warnings      always, one line each: "quadsim: <who>: warning: <text>" (Console::Warning,
//                 the one place that prints them);
//   progress      on a terminal a live line rewritten in place; otherwise a line every
//                 kProgressEvery seconds (the environment's QUADSIM_PROGRESS_EVERY, in
//                 seconds, when set); -q / --quiet silences it;
//   status        always one final line (Console::Status); on a terminal `run` prints its
//                 summary table instead (docs/contracts.md).
#ifndef QUADSIM_APPS_CLI_CONSOLE_H_
#define QUADSIM_APPS_CLI_CONSOLE_H_

#include <chrono>
#include <mutex>
#include <string>

namespace quadsim {

class Console {
 public:
  static constexpr double kProgressEvery = 5.0;  // s, between progress lines off a terminal

  explicit Console(bool quiet);
  // stderr is a terminal and not quiet: live progress, headers and summary tables.
  bool live() const { return live_; }
  // A progress text (no newline). Thread-safe.
  void Progress(const std::string& text);
  // Ends a live progress line (a newline on a terminal after a Progress).
  void EndProgress();
  // A warning about `who` (a scenario or study name), always printed.
  void Warning(const std::string& who, const std::string& text);
  // A line printed always ("quadsim: " is prepended).
  void Status(const std::string& text);
  // A line printed unless quiet ("quadsim: " is prepended).
  void Note(const std::string& text);

 private:
  bool quiet_, live_;
  double every_ = kProgressEvery;
  bool open_line_ = false;
  std::chrono::steady_clock::time_point last_;
  std::mutex mutex_;
};

}  // namespace quadsim

#endif  // QUADSIM_APPS_CLI_CONSOLE_H_
