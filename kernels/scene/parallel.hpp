#pragma once
// A minimal parallel loop for the rendering phase (outside SimGrid: no S4U calls here).
// Work items are handed out dynamically so uneven items balance across both cores.
#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sortlast {

inline int default_threads() {
  return std::max(1u, std::thread::hardware_concurrency());
}

// A long loop's progress, for the program's terminal line (tools/study/progress_line.hpp): when
// set, parallel_for calls it with (items done, count) after each item, from its threads. Set
// and cleared by the main thread between loops; empty by default (the kernels print nothing).
inline std::function<void(int, int)>& loop_progress() {
  static std::function<void(int, int)> report;
  return report;
}

// Calls fn(i) for i in [0, count) on up to `threads` threads; rethrows the first exception.
template <class Fn> void parallel_for(int count, int threads, Fn&& fn) {
  threads = std::max(1, std::min(threads, count));
  const std::function<void(int, int)>& report = loop_progress();
  std::atomic<int> done{0};
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (int i = next++; i < count; i = next++) {
      try {
        fn(i);
        if (report) report(++done, count);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = count; // stop handing out work
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool)
    t.join();
  if (error) std::rethrow_exception(error);
}

} // namespace sortlast
