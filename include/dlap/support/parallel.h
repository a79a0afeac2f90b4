// The one place dlap meets its thread library. With oneTBB (DLAP_HAS_TBB, set by the
// build when TBB is found) the loops run on TBB's scheduler; without it they run serially in
// index order (CGAL's packages make the same choice with their ConcurrencyTag). Every loop
// writes disjoint outputs or sums in an order fixed by the data, so no result depends on the
// scheduling or on the number of threads.
#ifndef DLAP_SUPPORT_PARALLEL_H
#define DLAP_SUPPORT_PARALLEL_H

#include <cstddef>
#include <utility>

#if DLAP_HAS_TBB
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace dlap::internal {

/// Calls run(begin, end) on disjoint subranges covering [0, n), in parallel with TBB;
/// `grain` is the smallest subrange worth a task.
template <class Run>
void parallel_for_ranges(std::size_t n, std::size_t grain, Run&& run) {
#if DLAP_HAS_TBB
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) { run(r.begin(), r.end()); });
#else
  (void)grain;
  if (n > 0) run(std::size_t(0), n);
#endif
}

/// Calls run(i) for every i in [0, n), in parallel with TBB.
template <class Run>
void parallel_for_each_index(std::size_t n, Run&& run) {
#if DLAP_HAS_TBB
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) { run(i); });
#else
  for (std::size_t i = 0; i < n; ++i) run(i);
#endif
}

/// The number of threads the loops above may use (1 without TBB).
inline int max_concurrency() {
#if DLAP_HAS_TBB
  return tbb::this_task_arena::max_concurrency();
#else
  return 1;
#endif
}

/// One T per thread, created on first use by each thread (T must be default-constructible).
#if DLAP_HAS_TBB
template <class T>
using Per_thread = tbb::enumerable_thread_specific<T>;
#else
template <class T>
class Per_thread {
 public:
  T& local() { return value_; }

 private:
  T value_;
};
#endif

}  // namespace dlap::internal

#endif
