// Where a thread is in a control-law library (controller/abi/law_library.h sets it around every
// call into the library), for the crash and hang reports of the command line and the studies.
#ifndef QUADSIM_CONTROLLER_ABI_LAW_CALL_H_
#define QUADSIM_CONTROLLER_ABI_LAW_CALL_H_

#include <atomic>
#include <limits>

namespace quadsim {

// The call into a law library a thread is making, kept for a crash or hang report (plain
// lock-free atomics: a signal handler or a watchdog thread may read them). `library` is null
// outside a call; `t` is the flight time of the call (NaN for create, reset and destroy).
struct LawCallSite {
  std::atomic<const char*> library{nullptr};  // LawLibrary::path()
  std::atomic<const char*> function{nullptr};  // e.g. "quadsim_law_compute"
  std::atomic<double> t{std::numeric_limits<double>::quiet_NaN()};  // s
};
// The calling thread's call site (thread-local; valid for the thread's lifetime).
LawCallSite* ThisThreadLawCall();

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_ABI_LAW_CALL_H_
