// Run independent tasks on a pool of threads, handing each result to one consumer at a time.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace phigamma {

/// Threads to use for a request of `threads` (0 or less: the hardware concurrency, at least 1).
inline int thread_count(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// Compute work(task) for every task on thread_count(threads) threads (the calling thread is one
/// of them); done(task, result) is called for each finished task, one call at a time, in
/// completion order. If done returns false, no further task is started and the run ends after
/// the tasks in flight. An exception thrown by work or done stops the run the same way and is
/// rethrown here (the first one) after every thread has finished.
template <class Task, class Work, class Done>
void run_tasks(const std::vector<Task>& tasks, int threads, const Work& work, const Done& done) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex m;
  std::exception_ptr error;
  auto worker = [&]() {
    for (;;) {
      const std::size_t i = next++;
      if (i >= tasks.size() || stop) return;
      try {
        auto result = work(tasks[i]);
        std::lock_guard<std::mutex> lock(m);
        if (!stop && !done(tasks[i], std::move(result))) stop = true;
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  };
  const int n = std::min<int>(thread_count(threads), static_cast<int>(std::max<std::size_t>(1, tasks.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace phigamma
