#pragma once

// Runs f(i) for i in [0, n) on up to `num_threads` threads (0 = all cores). Each index is done
// exactly once, by whichever thread takes it; f must only write to slots of its own index, so
// the result does not depend on the thread count.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace yardstick {

template <typename F>
void ParallelFor(size_t n, int num_threads, F&& f) {
  int threads = num_threads > 0 ? num_threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Small jobs are not worth a thread: at least 64 items each.
  threads = static_cast<int>(std::clamp<size_t>(n / 64, 1, static_cast<size_t>(std::max(1, threads))));
  if (threads == 1) {
    for (size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<size_t> next{0};
  const auto work = [&] {
    for (size_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) f(i);
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

}  // namespace yardstick
