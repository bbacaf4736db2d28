// Async-signal-safe pieces shared by the signal guard of the command line (apps/cli/guard.h) and
// the forked flights of the studies (apps/study/isolated_flight.h): a crash message naming the
// control-law library call the crashing thread was in (controller/abi/law_library.h
// LawCallSite), and the removal of a folder tree with system calls only.
#ifndef QUADSIM_APPS_STUDY_CRASH_REPORT_H_
#define QUADSIM_APPS_STUDY_CRASH_REPORT_H_

#include <cstddef>

namespace quadsim {

// "SIGSEGV, segmentation fault" (or "signal N").
const char* SignalName(int sig);

// A bounded text buffer filled without allocating (usable in a signal handler).
class SafeText {
 public:
  SafeText(char* buf, std::size_t size) : buf_(buf), size_(size) { buf_[0] = '\0'; }
  SafeText& Add(const char* s);
  SafeText& Add(long long v);
  // Fixed with up to 6 decimals, trailing zeros dropped; "nan" when not finite.
  SafeText& AddSeconds(double v);
  const char* c_str() const { return buf_; }
  std::size_t size() const { return len_; }

 private:
  char* buf_;
  std::size_t size_;
  std::size_t len_ = 0;
};

// Appends what crashed: "control law library 'L' crashed (SIGSEGV, segmentation fault) in
// quadsim_law_compute at t = 0.05 s" when the calling thread is inside a library call, else
// "quadsim crashed (SIGSEGV, segmentation fault) outside any control law library (an
// internal error)".
void AppendCrash(SafeText* text, int sig);

// Installs `handler` for SIGSEGV, SIGBUS, SIGABRT, SIGFPE and SIGILL on an alternate signal stack
// of the calling thread (a stack overflow in a law still gets its report), every signal blocked
// while it runs and the default action restored on entry (SA_RESETHAND: a crash inside the
// handler ends the process). Used by the command line's guard and by a study's forked flight.
void InstallCrashHandlers(void (*handler)(int));

// Removes `path` and everything under it with unlinkat/openat/getdents64 only (no allocation,
// async-signal-safe); symbolic links are removed, not followed. Best effort.
void RemoveTreeSafe(const char* path);

}  // namespace quadsim

#endif  // QUADSIM_APPS_STUDY_CRASH_REPORT_H_
