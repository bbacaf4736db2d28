// Parallel execution for studies and tuning: std::thread work sharing in which every job writes its
// result by index, so that a study gives bit-identical results with any number of threads.
#ifndef QUADSIM_CONTROLLER_TUNE_PARALLEL_FOR_H_
#define QUADSIM_CONTROLLER_TUNE_PARALLEL_FOR_H_

#include <functional>

namespace quadsim {

// Threads to use by default: the hardware concurrency (at least 1).
int DefaultThreadCount();

// Calls fn(i) for every i in [0, n) on min(threads, n) threads (threads <= 0: DefaultThreadCount).
// Jobs are handed out in index order; fn must write its result into slot i of a pre-sized
// container and not depend on other jobs. If a job throws, the remaining jobs are skipped and
// the first exception (lowest index among those thrown) is rethrown after all threads joined.
void ParallelFor(int n, int threads, const std::function<void(int)>& fn);

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_TUNE_PARALLEL_FOR_H_
