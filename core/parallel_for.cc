#include "core/parallel_for.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>

namespace yardstick {

int ThreadCount(int num_threads) {
  return num_threads > 0 ? num_threads : std::max(1, tbb::info::default_concurrency());
}

void ParallelFor(size_t n, const ParallelOptions& options, const std::function<void(size_t)>& f) {
  const size_t per_thread = std::max<size_t>(1, options.min_items_per_thread);
  const int threads =
      static_cast<int>(std::clamp<size_t>(n / per_thread, 1, static_cast<size_t>(ThreadCount(options.num_threads))));
  if (threads == 1) {
    for (size_t i = 0; i < n; ++i) f(i);
    return;
  }
  // oneTBB is built without ThreadSanitizer, so the ordering its scheduler gives (the caller's
  // writes before a task runs; every task's writes before execute returns) is invisible to TSan,
  // which then reports each result slot the caller reads after the loop as a race. One
  // release/acquire pair each way on an atomic of ours states that ordering where TSan sees it
  // (scripts/sanitize.sh tsan); otherwise it costs one atomic add per index.
  std::atomic<size_t> handoff{0};
  handoff.store(0, std::memory_order_release);
  struct JoinAcquire {
    std::atomic<size_t>& handoff;
    ~JoinAcquire() { handoff.load(std::memory_order_acquire); }  // also when a task threw
  } join{handoff};
  // One index per task (grain 1, simple_partitioner) and a cancellation check before each, so a
  // throw stops the loop between indices. oneTBB cancels the context on the first exception and
  // rethrows that very exception (std::rethrow_exception) from parallel_for, out of execute.
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::task_group_context context;
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, n, 1),
        [&](const tbb::blocked_range<size_t>& range) {
          handoff.load(std::memory_order_acquire);
          struct TaskRelease {
            std::atomic<size_t>& handoff;
            ~TaskRelease() { handoff.fetch_add(1, std::memory_order_release); }
          } release{handoff};
          for (size_t i = range.begin(); i != range.end(); ++i) {
            if (context.is_group_execution_cancelled()) return;
            f(i);
          }
        },
        tbb::simple_partitioner(), context);
  });
}

}  // namespace yardstick
