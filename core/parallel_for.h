#pragma once

// The project's one parallel loop (oneTBB underneath). ParallelFor runs f(i) for i in [0, n):
// each index exactly once when nothing throws; f writes only to slots of its own index, so the
// result never depends on the thread count. The first exception thrown by any f(i) cancels the
// indices not yet started and is rethrown on the calling thread as itself, type and message
// kept: an InputError from a worker still reaches the CLI as bad input (exit 2), anything else
// as an internal error (exit 3).

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>

namespace yardstick {

struct ParallelOptions {
  // Threads, the calling one included; 0 = all cores (ThreadCount). oneTBB runs no more threads
  // than there are cores, whatever this asks.
  int num_threads = 0;
  // Another thread starts only for at least this many indices: 64 for cheap items (one
  // frame's PnP), 1 for expensive ones (a frame through the front half, a rendered frame).
  size_t min_items_per_thread = 64;
};

// num_threads if positive, else every core this process may use (at least 1).
int ThreadCount(int num_threads);

// A loop that gets a single thread runs in index order on the calling thread.
void ParallelFor(size_t n, const ParallelOptions& options, const std::function<void(size_t)>& f);

// Cheap items: at least 64 indices a thread.
inline void ParallelFor(size_t n, int num_threads, const std::function<void(size_t)>& f) {
  ParallelFor(n, ParallelOptions{.num_threads = num_threads}, f);
}

// State a loop body keeps per thread across ParallelFor calls, built on first use by the thread
// that asks: the render pipeline's backends, since a GL context is current on one thread.
// What ReleaseLocal does not release goes with this object, on the thread that destroys it.
template <typename T>
class PerThread {
 public:
  explicit PerThread(std::function<std::unique_ptr<T>()> make) : make_(std::move(make)) {}

  T& Local() {
    const std::thread::id id = std::this_thread::get_id();
    {
      std::lock_guard lock(mutex_);
      if (auto it = states_.find(id); it != states_.end()) return *it->second;
    }
    std::unique_ptr<T> state = make_();  // unlocked: threads build theirs at once (a GL context takes a while)
    std::lock_guard lock(mutex_);
    return *(states_[id] = std::move(state));
  }

  // Destroys the calling thread's T, if it has one.
  void ReleaseLocal() {
    std::unique_ptr<T> state;
    {
      std::lock_guard lock(mutex_);
      auto it = states_.find(std::this_thread::get_id());
      if (it == states_.end()) return;
      state = std::move(it->second);
      states_.erase(it);
    }
  }

  size_t size() const {
    std::lock_guard lock(mutex_);
    return states_.size();
  }

 private:
  std::function<std::unique_ptr<T>()> make_;
  mutable std::mutex mutex_;
  std::map<std::thread::id, std::unique_ptr<T>> states_;
};

}  // namespace yardstick
