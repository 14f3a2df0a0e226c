// parallelFor returned while a worker thread still read the caller's work shares: the shares
// lived in an inner block that ended before the threads were joined (a use after free that
// crashed IsosurfaceBudget about once in ten runs; valgrind and ASan name it at once).
#include <gtest/gtest.h>
#include <lucent/core/parallel.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace lucent {
namespace {

TEST(ParallelForLifetime, ReturnsOnlyAfterEveryWorkerIsDone) {
    for (int round = 0; round < 20; ++round) {
        std::atomic<int> running{0};
        std::atomic<int> done{0};
        // Item 1 (the second thread's) outlasts item 0 (the caller's): the caller finds no work
        // left while the other thread is still inside its loop.
        parallelFor(
            2,
            [&](std::int64_t i) {
                ++running;
                if (i == 1)
                    std::this_thread::sleep_for(std::chrono::milliseconds(5));
                ++done;
                --running;
            },
            2);
        EXPECT_EQ(done.load(), 2);
        EXPECT_EQ(running.load(), 0);
        // Reuse the freed memory at once, as the next parallelFor of an extraction does.
        std::vector<std::uint64_t> scribble(64, ~0ull);
        parallelFor(
            static_cast<std::int64_t>(scribble.size()), [&](std::int64_t i) { scribble[i] = 0; },
            2);
        for (const auto v : scribble) ASSERT_EQ(v, 0u);
    }
}

}  // namespace
}  // namespace lucent
