#include "apps/cli/guard.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

#include "apps/io/write_error.h"
#include "apps/study/crash_report.h"

namespace quadsim {
namespace {

constexpr int kSlots = 16;
constexpr std::size_t kPath = 4096;

// A registered staging folder: state 0 free, 1 being written, 2 armed.
struct Slot {
  std::atomic<int> state{0};
  char stage[kPath];
  char created[kPath];
};
Slot g_slots[kSlots];
// Set by the first of the interrupt handler and StopProcess to end the process: the other then
// only waits for it (a signal mask is per thread, so a SIGINT on the main thread could otherwise
// remove the folders and print a second time while the watchdog's thread stops the process).
std::atomic<bool> g_stopping{false};

void WriteAll(const char* s, std::size_t n) { (void)WriteAllBytes(STDERR_FILENO, s, n); }

void RemoveGuarded() {
  for (Slot& s : g_slots) {
    if (s.state.load() != 2) continue;
    RemoveTreeSafe(s.stage);
    if (s.created[0] != '\0') ::rmdir(s.created);  // only when empty
  }
}

void OnInterrupt(int sig) {
  if (g_stopping.exchange(true)) {
    for (;;) ::pause();  // StopProcess is ending the process
  }
  RemoveGuarded();
  char buf[160];
  SafeText text(buf, sizeof buf);
  text.Add("\nquadsim: interrupted (").Add(SignalName(sig)).Add(
      "): stopped, partial outputs removed\n");
  WriteAll(text.c_str(), text.size());
  ::_exit(128 + sig);
}

void OnCrash(int sig) {
  char buf[1024];
  SafeText text(buf, sizeof buf);
  text.Add("\nquadsim: ");
  AppendCrash(&text, sig);
  text.Add("; partial outputs removed\n");
  RemoveGuarded();
  WriteAll(text.c_str(), text.size());
  // the default action, now: the process ends by this signal (a core dump where enabled)
  struct sigaction dfl;
  std::memset(&dfl, 0, sizeof dfl);
  dfl.sa_handler = SIG_DFL;
  ::sigaction(sig, &dfl, nullptr);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, sig);
  ::pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
  ::raise(sig);
  ::_exit(128 + sig);
}

}  // namespace

void InstallSignalGuard() {
  static std::atomic<bool> installed{false};
  if (installed.exchange(true)) return;
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sigfillset(&sa.sa_mask);  // one handler at a time
  sa.sa_handler = OnInterrupt;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  InstallCrashHandlers(OnCrash);  // a stack overflow in a law still gets its message
}

int GuardStaging(const std::string& stage, const std::string& created_dir) {
  if (stage.size() >= kPath || created_dir.size() >= kPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_slots[i].stage, stage.c_str(), stage.size() + 1);
    std::memcpy(g_slots[i].created, created_dir.c_str(), created_dir.size() + 1);
    g_slots[i].state.store(2);
    return i;
  }
  return -1;
}

void UnguardStaging(int slot) {
  if (slot >= 0 && slot < kSlots) g_slots[slot].state.store(0);
}

void StopProcess(const std::string& message, int code) {
  // no interrupt handler may run while the folders go (on this thread: the mask; on another:
  // g_stopping, which makes it wait)
  sigset_t all;
  sigfillset(&all);
  ::pthread_sigmask(SIG_BLOCK, &all, nullptr);
  if (g_stopping.exchange(true)) {
    for (;;) ::pause();  // an interrupt is ending the process
  }
  RemoveGuarded();
  const std::string line = "\nquadsim: " + message + "; partial outputs removed\n";
  WriteAll(line.c_str(), line.size());
  ::_exit(code);
}

}  // namespace quadsim
