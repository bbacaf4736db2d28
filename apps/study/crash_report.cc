#include "apps/study/crash_report.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "controller/abi/law_call.h"

namespace quadsim {
namespace {

// The record getdents64 fills (linux/dirent.h, declared here to stay in user-space headers).
struct Dirent64 {
  std::uint64_t d_ino;
  std::int64_t d_off;
  unsigned short d_reclen;
  unsigned char d_type;
  char d_name[1];
};

void RemoveAt(int parent, const char* name, int depth) {
  if (::unlinkat(parent, name, 0) == 0) return;  // a file or a link
  if (depth > 32) return;
  const int fd = ::openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  // listing while removing may skip entries: list again until a pass finds nothing
  for (int pass = 0; pass < 64; ++pass) {
    bool removed = false;
    ::lseek(fd, 0, SEEK_SET);
    alignas(8) char buf[2048];
    for (;;) {
      const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
      if (n <= 0) break;
      for (long off = 0; off < n;) {
        const Dirent64* d = reinterpret_cast<const Dirent64*>(buf + off);
        off += d->d_reclen;
        if (std::strcmp(d->d_name, ".") == 0 || std::strcmp(d->d_name, "..") == 0) continue;
        RemoveAt(fd, d->d_name, depth + 1);
        removed = true;
      }
    }
    if (!removed) break;
  }
  ::close(fd);
  ::unlinkat(parent, name, AT_REMOVEDIR);
}

}  // namespace

const char* SignalName(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV, segmentation fault";
    case SIGBUS: return "SIGBUS, bus error";
    case SIGABRT: return "SIGABRT, abort";
    case SIGFPE: return "SIGFPE, arithmetic exception";
    case SIGILL: return "SIGILL, illegal instruction";
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGKILL: return "SIGKILL";
    default: return nullptr;
  }
}

SafeText& SafeText::Add(const char* s) {
  for (; s != nullptr && *s != '\0' && len_ + 1 < size_; ++s) buf_[len_++] = *s;
  buf_[len_] = '\0';
  return *this;
}

SafeText& SafeText::Add(long long v) {
  char digits[24];
  int n = 0;
  unsigned long long u = v < 0 ? 0ULL - static_cast<unsigned long long>(v)
                               : static_cast<unsigned long long>(v);
  do {
    digits[n++] = static_cast<char>('0' + u % 10);
    u /= 10;
  } while (u != 0 && n < 22);
  if (v < 0) Add("-");
  char out[24];
  for (int i = 0; i < n; ++i) out[i] = digits[n - 1 - i];
  out[n] = '\0';
  return Add(out);
}

SafeText& SafeText::AddSeconds(double v) {
  if (!std::isfinite(v) || std::fabs(v) > 1e15) return Add("nan");
  if (v < 0) {
    Add("-");
    v = -v;
  }
  long long micro = static_cast<long long>(v * 1e6 + 0.5);
  Add(micro / 1000000);
  long long frac = micro % 1000000;
  if (frac == 0) return *this;
  char f[8] = {'.', 0, 0, 0, 0, 0, 0, 0};
  for (int i = 6; i >= 1; --i) {
    f[i] = static_cast<char>('0' + frac % 10);
    frac /= 10;
  }
  int end = 6;
  while (end > 1 && f[end] == '0') f[end--] = '\0';
  return Add(f);
}

void AppendCrash(SafeText* text, int sig) {
  const LawCallSite* site = ThisThreadLawCall();
  const char* lib = site->library.load(std::memory_order_relaxed);
  const char* name = SignalName(sig);
  if (lib == nullptr) {
    text->Add("quadsim crashed (");
    if (name != nullptr) {
      text->Add(name);
    } else {
      text->Add("signal ").Add(static_cast<long long>(sig));
    }
    text->Add(") outside any control law library (an internal error)");
    return;
  }
  text->Add("control law library '").Add(lib).Add("' crashed (");
  if (name != nullptr) {
    text->Add(name);
  } else {
    text->Add("signal ").Add(static_cast<long long>(sig));
  }
  text->Add(") in ").Add(site->function.load(std::memory_order_relaxed));
  const double t = site->t.load(std::memory_order_relaxed);
  if (!std::isnan(t)) text->Add(" at t = ").AddSeconds(t).Add(" s");
}

void RemoveTreeSafe(const char* path) {
  if (path == nullptr || path[0] == '\0') return;
  RemoveAt(AT_FDCWD, path, 0);
}

void InstallCrashHandlers(void (*handler)(int)) {
  static char alt_stack[64 * 1024];  // one per process: the main thread's (a fork's copy its own)
  stack_t ss;
  std::memset(&ss, 0, sizeof ss);
  ss.ss_sp = alt_stack;
  ss.ss_size = sizeof alt_stack;
  ::sigaltstack(&ss, nullptr);
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = handler;
  sigfillset(&sa.sa_mask);
  sa.sa_flags = SA_ONSTACK | SA_RESETHAND;
  for (int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) ::sigaction(sig, &sa, nullptr);
}

}  // namespace quadsim
