#include "apps/study/isolated_flight.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "apps/io/write_error.h"
#include "apps/study/crash_report.h"
#include "controller/abi/law_call.h"

namespace quadsim {
namespace {

// ---- the Flight as bytes (every field; a new field of Flight must be added here and below)

class Writer {
 public:
  void Raw(const void* p, std::size_t n) {
    if (n != 0) out_.append(static_cast<const char*>(p), n);  // p may be null when n is 0
  }
  void Num(double v) { Raw(&v, sizeof v); }
  void Int(std::int64_t v) { Raw(&v, sizeof v); }
  void Str(const std::string& s) {
    Int(static_cast<std::int64_t>(s.size()));
    Raw(s.data(), s.size());
  }
  template <class M>
  void Vec(const M& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) Num(m[i]);
  }
  std::string& out() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : in_(in) {}
  bool Raw(void* p, std::size_t n) {
    if (!ok_ || in_.size() - pos_ < n) return ok_ = false;
    if (n == 0) return true;  // p may be an empty vector's null data(): memcpy must not see it
    std::memcpy(p, in_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  double Num() {
    double v = 0;
    Raw(&v, sizeof v);
    return v;
  }
  std::int64_t Int() {
    std::int64_t v = 0;
    Raw(&v, sizeof v);
    return v;
  }
  std::string Str() {
    const std::int64_t n = Int();
    if (n < 0 || static_cast<std::size_t>(n) > in_.size() - pos_) {
      ok_ = false;
      return std::string();
    }
    std::string s(in_.data() + pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  template <class M>
  void Vec(M* m) {
    for (Eigen::Index i = 0; i < m->size(); ++i) (*m)[i] = Num();
  }
  bool done() const { return ok_ && pos_ == in_.size(); }
  bool ok() const { return ok_; }

 private:
  const std::string& in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

// ---- the child's side

int g_report_fd = -1;  // the pipe to the parent, for the crash handler

// What the child sends is one frame: its length (8 bytes) and the message, whose first byte
// says what it is: 'R' a Flight (EncodeFlight), 'S' a ScenarioError's text, 'E' another
// exception's, 'C' a crash (the flight time, 8 bytes, then the text). The parent reads the
// frame's length, not up to end of file: a sibling child forked meanwhile may hold this pipe's
// write end open as long as it lives.
void WriteFrame(int fd, const char* message, std::size_t n) {
  const std::uint64_t len = n;
  (void)WriteAllBytes(fd, reinterpret_cast<const char*>(&len), sizeof len);  // best effort
  (void)WriteAllBytes(fd, message, n);
}

// A crash in the child: a 'C' frame to the parent, then the child ends (the parent reports
// it; nothing of the child's is left to clean).
void OnChildCrash(int sig) {
  char buf[1024];
  buf[0] = 'C';
  const double t = ThisThreadLawCall()->t.load(std::memory_order_relaxed);
  std::memcpy(buf + 1, &t, sizeof t);
  SafeText text(buf + 9, sizeof buf - 9);
  AppendCrash(&text, sig);
  WriteFrame(g_report_fd, buf, 9 + text.size());
  ::_exit(128 + sig);
}

[[noreturn]] void RunChild(int fd, const Scenario& s, const FlyOptions& o) {
  g_report_fd = fd;
  // the parent's handlers (the command line's guard removes the parent's outputs) are not
  // the child's: an interrupt ends it quietly, a crash is reported to the parent
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = SIG_DFL;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGPIPE, &sa, nullptr);
  InstallCrashHandlers(OnChildCrash);
  sigset_t none;
  sigemptyset(&none);
  ::pthread_sigmask(SIG_SETMASK, &none, nullptr);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlives the study
  FlyOptions child = o;
  child.isolation = FlyOptions::Isolation::kNone;
  child.cancel = nullptr;
  // a call into the library that never returns: an 'E' frame naming it, and the child ends
  const std::string library = s.law ? s.law->path() : std::string();
  LawCallWatchdog watchdog(s.law ? o.time_limit : 0.0, ThisThreadLawCall(),
                           [&](const char* function, double t) {
                             const std::string e =
                                 "E" + LawCallTimeLimitText(library, function, t, o.time_limit) +
                                 "; stopped";
                             WriteFrame(fd, e.data(), e.size());
                             ::_exit(1);
                           });
  std::string out;
  try {
    out = "R" + EncodeFlight(Fly(s, child));
  } catch (const ScenarioError& e) {
    out = std::string("S") + e.what();
  } catch (const std::exception& e) {
    out = std::string("E") + e.what();
  }
  WriteFrame(fd, out.data(), out.size());
  ::_exit(0);
}

Flight Failed(const Scenario& s, const std::string& why, double t = -1.0) {
  Flight f;
  f.duration = s.duration;
  f.status = FlightStatus::kError;
  f.status_time = t;
  f.status_reason = why;
  f.error = why;
  return f;
}

std::string Label(const Scenario& s) {
  return s.law ? "control law library '" + s.law->path() + "'" : "the flight";
}

}  // namespace

std::string EncodeFlight(const Flight& f) {
  Writer w;
  w.Int(static_cast<std::int64_t>(f.status));
  w.Num(f.status_time);
  w.Str(f.status_reason);
  w.Str(f.error);
  w.Num(f.duration);
  w.Num(f.t_end);
  w.Vec(f.iae);
  w.Vec(f.ise);
  w.Vec(f.itae);
  w.Vec(f.itse);
  w.Vec(f.chattering);
  w.Num(f.peak_rotor_speed);
  w.Num(f.time_saturated);
  w.Num(f.final_error);
  w.Num(f.wall_time);
  w.Int(static_cast<std::int64_t>(f.trace.columns.size()));
  for (const std::string& c : f.trace.columns) w.Str(c);
  w.Int(static_cast<std::int64_t>(f.trace.data.size()));
  w.Raw(f.trace.data.data(), f.trace.data.size() * sizeof(double));
  return std::move(w.out());
}

bool DecodeFlight(const std::string& bytes, Flight* f) {
  Reader r(bytes);
  const std::int64_t status = r.Int();
  if (status < 0 || status > static_cast<std::int64_t>(FlightStatus::kBatteryDepleted)) {
    return false;
  }
  f->status = static_cast<FlightStatus>(status);
  f->status_time = r.Num();
  f->status_reason = r.Str();
  f->error = r.Str();
  f->duration = r.Num();
  f->t_end = r.Num();
  r.Vec(&f->iae);
  r.Vec(&f->ise);
  r.Vec(&f->itae);
  r.Vec(&f->itse);
  r.Vec(&f->chattering);
  f->peak_rotor_speed = r.Num();
  f->time_saturated = r.Num();
  f->final_error = r.Num();
  f->wall_time = r.Num();
  const std::int64_t nc = r.Int();
  if (!r.ok() || nc < 0 || nc > 10000) return false;
  f->trace.columns.resize(static_cast<std::size_t>(nc));
  for (std::string& c : f->trace.columns) c = r.Str();
  const std::int64_t nd = r.Int();
  if (!r.ok() || nd < 0 || static_cast<std::size_t>(nd) > bytes.size() / sizeof(double)) {
    return false;
  }
  f->trace.data.resize(static_cast<std::size_t>(nd));
  r.Raw(f->trace.data.data(), f->trace.data.size() * sizeof(double));
  return r.done();
}

Flight FlyIsolated(const Scenario& s, const FlyOptions& o) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    return Failed(s, std::string("cannot isolate the flight: pipe: ") + std::strerror(errno));
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return Failed(s, std::string("cannot isolate the flight: fork: ") + std::strerror(e));
  }
  if (pid == 0) {
    ::close(fds[0]);
    RunChild(fds[1], s, o);
  }
  ::close(fds[1]);
  // read until the child closes its end (a stalled law call ends the child itself:
  // LawCallWatchdog in RunChild); stop it on a cancel
  std::string bytes;
  bool cancelled = false, exited = false;
  int status = 0;
  char buf[65536];
  for (;;) {
    if (o.cancel != nullptr && o.cancel->load()) {
      cancelled = true;
      break;
    }
    // the whole frame read: done (the child exits right after writing it)
    std::uint64_t len = 0;
    if (bytes.size() >= sizeof len) {
      std::memcpy(&len, bytes.data(), sizeof len);
      if (bytes.size() - sizeof len >= len) break;
    }
    struct pollfd p = {fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) {
      // a child that ended without its frame (killed from outside): stop waiting for it
      if (!exited && ::waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        continue;  // one more poll drains what it wrote
      }
      if (exited) break;
      continue;
    }
    if (ready < 0) break;
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buf, static_cast<std::size_t>(n));
  }
  if (cancelled) ::kill(pid, SIGKILL);
  ::close(fds[0]);
  while (!exited && ::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  // the message without its length
  {
    std::uint64_t len = 0;
    if (bytes.size() >= sizeof len) std::memcpy(&len, bytes.data(), sizeof len);
    if (bytes.size() >= sizeof len && bytes.size() - sizeof len == len) {
      bytes.erase(0, sizeof len);
    } else {
      bytes.clear();  // incomplete: as if nothing came
    }
  }
  if (cancelled) return Failed(s, "cancelled");
  if (!bytes.empty() && bytes[0] == 'R' && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    Flight f;
    if (DecodeFlight(bytes.substr(1), &f)) return f;
    return Failed(s, "the isolated flight's result could not be read (an internal error)");
  }
  if (!bytes.empty() && bytes[0] == 'S') throw ScenarioError(bytes.substr(1));
  if (!bytes.empty() && bytes[0] == 'E') return Failed(s, bytes.substr(1));
  if (bytes.size() >= 9 && bytes[0] == 'C') {
    double t = NAN;
    std::memcpy(&t, bytes.data() + 1, sizeof t);
    return Failed(s, bytes.substr(9), std::isfinite(t) ? t : -1.0);
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = SignalName(sig);
    return Failed(s, Label(s) + ": the flight's process ended by " +
                         (name != nullptr ? std::string(name) : "signal " + std::to_string(sig)));
  }
  return Failed(s, Label(s) + ": the flight's process ended with status " +
                       std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                       " without a result");
}

}  // namespace quadsim
