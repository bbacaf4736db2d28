#include "controller/tune/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace quadsim {

int DefaultThreadCount() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

int ThreadsFor(int n, int threads) {
  if (threads <= 0) threads = DefaultThreadCount();
  return std::max(1, std::min({threads, n, kMaxThreads}));
}

void ParallelFor(int n, int threads, const std::function<void(int)>& fn) {
  if (n <= 0) return;
  threads = ThreadsFor(n, threads);
  std::atomic<int> next{0};
  // The lowest index thrown so far (n: none). Only the jobs after it are skipped: every lower
  // job was handed out before it and still runs, so the exception rethrown is the lowest of all
  // the jobs that throw, whatever the timing and the thread count.
  std::atomic<int> first_failed{n};
  std::mutex mu;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= n) return;
      if (i > first_failed.load()) continue;
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (i < first_failed.load()) {
          first_failed = i;
          error = std::current_exception();
        }
      }
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads - 1);
    // The calling thread is a worker too; a thread the system refuses (std::system_error) is
    // not fatal: the started ones share its jobs, and every started thread is joined.
    for (int t = 1; t < threads; ++t) {
      try {
        pool.emplace_back(worker);
      } catch (const std::system_error&) {
        break;
      }
    }
    worker();
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace quadsim
