// The command line's signal guard: what the process does when it is interrupted (SIGINT,
// SIGTERM) or crashes (SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL; in practice a control-law
// library, which runs inside the process). Every staging folder of an output folder
// (apps/cli/out_dir.h) is registered here while it exists; the handler removes them (and an
// output folder the run created, if then empty), prints one line on stderr and ends the process:
//   SIGINT, SIGTERM   "quadsim: interrupted (SIGINT): stopped, partial outputs removed",
//                     exit status 128 + the signal (130, 143), as a shell reports it;
//   a crash           "quadsim: control law library 'L' crashed (SIGSEGV, segmentation fault)
//                     in quadsim_law_compute at t = 0.05 s; partial outputs removed", then the
//                     signal's default action (the process ends by that signal).
// Only main installs it; a library (the Python module) never changes process-wide handlers.
#ifndef QUADSIM_APPS_CLI_GUARD_H_
#define QUADSIM_APPS_CLI_GUARD_H_

#include <string>

namespace quadsim {

// Installs the handlers (idempotent), with an alternate signal stack for the main thread.
void InstallSignalGuard();

// Registers a staging folder to remove on a signal, and `created_dir` (may be empty) to remove
// if it is then empty. Returns the slot for UnguardStaging, or -1 when all slots are taken.
int GuardStaging(const std::string& stage, const std::string& created_dir);
void UnguardStaging(int slot);

// Ends the process from any thread (a flight over its time limit, stuck in a library): the
// guarded staging folders removed, "quadsim: <message>; partial outputs removed" on stderr,
// _exit(code).
[[noreturn]] void StopProcess(const std::string& message, int code);

}  // namespace quadsim

#endif  // QUADSIM_APPS_CLI_GUARD_H_
