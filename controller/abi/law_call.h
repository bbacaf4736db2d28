// Where a thread is in a control-law library (controller/abi/law_library.h sets it around every
// call into the library), for the crash and hang reports of the command line and the studies.
#ifndef QUADSIM_CONTROLLER_ABI_LAW_CALL_H_
#define QUADSIM_CONTROLLER_ABI_LAW_CALL_H_

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>

namespace quadsim {

// The call into a law library a thread is making, kept for a crash or hang report (plain
// lock-free atomics: a signal handler or a watchdog thread may read them). `library` is null
// outside a call; `t` is the flight time of the call (NaN for create, reset and destroy).
struct LawCallSite {
  std::atomic<const char*> library{nullptr};  // LawLibrary::path()
  std::atomic<const char*> function{nullptr};  // e.g. "quadsim_law_compute"
  std::atomic<double> t{std::numeric_limits<double>::quiet_NaN()};  // s
  std::atomic<std::uint64_t> calls{0};  // calls entered so far (a new call changes it)
};
// The calling thread's call site (thread-local; valid for the thread's lifetime).
LawCallSite* ThisThreadLawCall();

// The time limit of a call into a law library (--time-limit): a thread that watches `site` and,
// when one call has not returned after `limit` seconds of wall time, calls on_stall(function, t)
// once, from its own thread (which must end the process or the flight: the call never
// returns). Time spent outside library calls (the model, the plant, video, files) never counts,
// so a long flight is not stopped. limit <= 0: no watching. Checks a few times per limit (at
// most once per second), so a stalled call is caught within limit + max(limit / 8, 1 s).
class LawCallWatchdog {
 public:
  using OnStall = std::function<void(const char* function, double t)>;
  LawCallWatchdog(double limit, const LawCallSite* site, OnStall on_stall);
  ~LawCallWatchdog();
  LawCallWatchdog(const LawCallWatchdog&) = delete;
  LawCallWatchdog& operator=(const LawCallWatchdog&) = delete;

 private:
  void Watch();

  double limit_;
  const LawCallSite* site_;
  OnStall on_stall_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_ABI_LAW_CALL_H_
