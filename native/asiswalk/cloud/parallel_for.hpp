#pragma once
// A small deterministic-friendly parallel loop: [0, count) is cut into fixed chunks that
// threads take in turn; each chunk writes only its own output slots, so the result does
// not depend on scheduling. The calling thread works too and is the only one that calls
// Progress (so a Python callback is called from one thread); Cancelled or any exception
// thrown by a chunk stops the others and is rethrown here.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "asiswalk/progress.hpp"

namespace asiswalk::cloud {

// threads <= 0: std::thread::hardware_concurrency().
inline int resolve_threads(int threads) {
  if (threads > 0) return threads;
  unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

// fn(begin, end) is called for consecutive chunks of at most `chunk` items.
// Progress goes from f0 to f1 of the job, under `stage`.
template <class Fn>
void parallel_for(std::size_t count, std::size_t chunk, int threads, Fn&& fn,
                  Progress* progress = nullptr, const std::string& stage = "",
                  double f0 = 0.0, double f1 = 1.0) {
  if (count == 0) return;
  chunk = std::max<std::size_t>(chunk, 1);
  const std::size_t chunks = (count + chunk - 1) / chunk;
  const int n = std::max(1, std::min<int>(resolve_threads(threads), static_cast<int>(chunks)));
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](bool reporter) {
    while (!stop.load(std::memory_order_relaxed)) {
      std::size_t c = next.fetch_add(1);
      if (c >= chunks) break;
      try {
        std::size_t b = c * chunk, e = std::min(count, b + chunk);
        fn(b, e);
        std::size_t d = done.fetch_add(1) + 1;
        if (reporter && progress)
          progress->report(f0 + (f1 - f0) * static_cast<double>(d) / chunks, stage);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(n - 1);
  for (int t = 1; t < n; ++t) pool.emplace_back(work, false);
  work(true);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace asiswalk::cloud
