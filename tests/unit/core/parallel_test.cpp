#include <gtest/gtest.h>
#include <lucent/core/parallel.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace lucent {
namespace {

// Every item runs exactly once, whatever the thread count, also when some shares are far more
// expensive than others (the threads that finish early take over the rest) and when there are
// fewer items than threads.
TEST(ParallelFor, RunsEveryItemExactlyOnce) {
    for (const std::int64_t count : {1, 2, 3, 7, 64, 1000}) {
        for (const int threads : {1, 2, 3, 4, 8}) {
            std::vector<std::atomic<int>> runs(static_cast<std::size_t>(count));
            parallelFor(
                count,
                [&](std::int64_t i) {
                    // The first quarter is slow: its share's owner falls behind.
                    if (i < count / 4)
                        std::this_thread::sleep_for(std::chrono::microseconds(200));
                    runs[static_cast<std::size_t>(i)].fetch_add(1);
                },
                threads);
            for (std::int64_t i = 0; i < count; ++i) {
                ASSERT_EQ(runs[static_cast<std::size_t>(i)].load(), 1)
                    << "item " << i << " of " << count << ", " << threads << " threads";
            }
        }
    }
}

// A thread runs its share in order, so the items one thread runs one after another are mostly
// neighbours (what keeps image tiles' cache lines warm); with one thread the order is 0, 1, ...
TEST(ParallelFor, ThreadsRunContiguousStretches) {
    std::vector<std::int64_t> serial;
    parallelFor(
        5, [&](std::int64_t i) { serial.push_back(i); }, 1);
    EXPECT_EQ(serial, (std::vector<std::int64_t>{0, 1, 2, 3, 4}));

    constexpr std::int64_t kCount = 400;
    std::vector<std::thread::id> owner(kCount);
    parallelFor(
        kCount,
        [&](std::int64_t i) {
            owner[static_cast<std::size_t>(i)] = std::this_thread::get_id();
            std::this_thread::sleep_for(std::chrono::microseconds(50));
        },
        2);
    int changes = 0;
    for (std::int64_t i = 1; i < kCount; ++i)
        changes += owner[std::size_t(i)] != owner[std::size_t(i - 1)];
    // Two shares meet in the middle, and the end may be shared out by stealing from the back:
    // a handful of changes of thread, not one every item or two as handing out the next item
    // to whichever thread asks gives.
    EXPECT_LE(changes, 12);
}

}  // namespace
}  // namespace lucent
