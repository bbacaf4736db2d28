// Parallel execution for studies and tuning: std::thread work sharing in which every job writes its
// result by index, so that a study gives bit-identical results with any number of threads.
#ifndef QUADSIM_CONTROLLER_TUNE_PARALLEL_FOR_H_
#define QUADSIM_CONTROLLER_TUNE_PARALLEL_FOR_H_

#include <functional>

namespace quadsim {

// Threads to use by default: the hardware concurrency (at least 1).
int DefaultThreadCount();

// At most this many threads (a larger request is clamped; apps/studies/README.md).
constexpr int kMaxThreads = 256;

// The threads ParallelFor uses for n jobs: min(threads, n, kMaxThreads), threads <= 0 meaning
// DefaultThreadCount(); at least 1.
int ThreadsFor(int n, int threads);

// Calls fn(i) for every i in [0, n) on ThreadsFor(n, threads) threads. When the system refuses
// to start a thread, the threads already started (at least the calling one) do all the jobs.
// Jobs are handed out in index order; fn must write its result into slot i of a pre-sized
// container and not depend on other jobs. If a job throws, the jobs after it are skipped, and
// after all threads joined the exception of the lowest index that throws is rethrown (the same
// one on any thread count: every job before a thrown one still runs).
void ParallelFor(int n, int threads, const std::function<void(int)>& fn);

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_TUNE_PARALLEL_FOR_H_
