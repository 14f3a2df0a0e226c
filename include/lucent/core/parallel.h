// Parallel loops over independent work items (slices, image tiles). Each thread starts on a
// contiguous share of the items and threads that finish early take over the rest of the
// others' shares, so the order is not fixed: each item's result must depend only on the item,
// so that output is identical for any thread count.
#pragma once

#include <cstdint>
#include <functional>

namespace lucent {

// Threads to use when the caller says 0: the hardware concurrency (at least 1).
int defaultThreadCount();

// Calls fn(i) for every i in [0, count), on up to nThreads threads (0 = default). With
// nThreads == 1 it runs serially on the calling thread, which is the debugging path.
void parallelFor(std::int64_t count, const std::function<void(std::int64_t)>& fn, int nThreads = 0);

// Reports progress of long work as a fraction in [0, 1]. Returning false asks the work to
// stop early (cancellation); the work then returns as soon as it can.
using ProgressFn = std::function<bool(double fraction)>;

}  // namespace lucent
