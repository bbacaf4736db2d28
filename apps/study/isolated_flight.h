// One study flight in a forked child process: a control-law library runs inside the process
// (controller/abi/quadsim_law.h), so a law that crashes (SIGSEGV, SIGBUS, SIGABRT, ...) or whose
// call never returns would take a whole campaign down. Flown in a child, it costs its flight:
// the Flight ends with status error and a status_reason naming the library, the call and the
// flight time (a crash), or the time limit (a hang; the child is killed). A flight that
// finishes comes back through a pipe field by field, bit for bit what the same Fly returns in
// the process, so a study's outputs do not depend on the isolation or the thread count.
#ifndef QUADSIM_APPS_STUDY_ISOLATED_FLIGHT_H_
#define QUADSIM_APPS_STUDY_ISOLATED_FLIGHT_H_

#include <string>

#include "apps/study/studies.h"

namespace quadsim {

// Flies Fly(s, o') in a child (o' = o without isolation and cancel) and returns its Flight. A
// ScenarioError in the child is thrown again here. Thread-safe (each call forks its own child).
Flight FlyIsolated(const Scenario& s, const FlyOptions& o);

// The Flight as bytes and back (exact: doubles as their bits). Decode returns false on a
// malformed buffer.
std::string EncodeFlight(const Flight& f);
bool DecodeFlight(const std::string& bytes, Flight* f);

}  // namespace quadsim

#endif  // QUADSIM_APPS_STUDY_ISOLATED_FLIGHT_H_
