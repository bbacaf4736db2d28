#include "apps/cli/console.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "apps/io/input_error.h"

namespace quadsim {

Console::Console(bool quiet)
    : quiet_(quiet), live_(!quiet && isatty(STDERR_FILENO) != 0),
      last_(std::chrono::steady_clock::now()) {
  // QUADSIM_PROGRESS_EVERY=SECONDS changes the interval off a terminal (tests use 0)
  const char* every = std::getenv("QUADSIM_PROGRESS_EVERY");
  if (every != nullptr) {
    char* end = nullptr;
    const double v = std::strtod(every, &end);
    if (end != every && *end == '\0' && v >= 0.0 && v < 1e6) every_ = v;
  }
}

void Console::Progress(const std::string& text) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (live_) {
    std::fprintf(stderr, "\r%s   ", text.c_str());
    open_line_ = true;
  } else {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < every_) return;
    last_ = now;
    std::fprintf(stderr, "quadsim: %s\n", text.c_str());
  }
  std::fflush(stderr);
}

void Console::EndProgress() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (open_line_) std::fprintf(stderr, "\n");
  open_line_ = false;
}

void Console::Warning(const std::string& who, const std::string& text) {
  EndProgress();
  std::fprintf(stderr, "quadsim: %s: warning: %s\n", EscapeControl(who).c_str(),
               EscapeControl(text).c_str());
}

void Console::Status(const std::string& text) {
  EndProgress();
  std::fprintf(stderr, "quadsim: %s\n", text.c_str());
}

void Console::Note(const std::string& text) {
  if (quiet_) return;
  EndProgress();
  std::fprintf(stderr, "quadsim: %s\n", text.c_str());
}

}  // namespace quadsim
