// parallelFor when the system refuses threads, and when fn throws: neither may end the process
// (a std::thread still joinable when an exception leaves its scope calls std::terminate).
#include <gtest/gtest.h>
#include <lucent/core/parallel.h>
#include <pthread.h>

#include <atomic>
#include <new>
#include <stdexcept>
#include <vector>

namespace lucent {
namespace {

// While alive, every new thread asks for a stack larger than the address space, so
// pthread_create fails (EAGAIN) and std::thread throws std::system_error.
class RefuseThreads {
public:
    RefuseThreads() {
        ok_ = pthread_getattr_default_np(&saved_) == 0;
        pthread_attr_t huge;
        pthread_attr_init(&huge);
        pthread_attr_setstacksize(&huge, std::size_t(1) << 50);
        ok_ = ok_ && pthread_setattr_default_np(&huge) == 0;
        pthread_attr_destroy(&huge);
    }
    ~RefuseThreads() {
        pthread_setattr_default_np(&saved_);
        pthread_attr_destroy(&saved_);
    }
    bool ok() const { return ok_; }

private:
    pthread_attr_t saved_{};
    bool ok_ = false;
};

TEST(ParallelFor, RunsEveryItemWhenNoThreadCanStart) {
    for (const std::int64_t count : {std::int64_t(5), std::int64_t(1000)}) {
        std::vector<std::atomic<int>> runs(static_cast<std::size_t>(count));
        {
            RefuseThreads refuse;
            if (!refuse.ok())
                GTEST_SKIP() << "cannot change the default thread attributes";
            parallelFor(
                count, [&](std::int64_t i) { runs[static_cast<std::size_t>(i)].fetch_add(1); }, 4);
        }
        for (std::int64_t i = 0; i < count; ++i) {
            ASSERT_EQ(runs[static_cast<std::size_t>(i)].load(), 1) << "item " << i;
        }
    }
}

TEST(ParallelFor, ExceptionOnAnyThreadReachesTheCaller) {
    for (const int threads : {1, 2, 4}) {
        std::atomic<int> ran{0};
        EXPECT_THROW(parallelFor(
                         64,
                         [&](std::int64_t i) {
                             ran.fetch_add(1);
                             if (i == 40)
                                 throw std::bad_alloc();
                         },
                         threads),
                     std::bad_alloc)
            << threads << " threads";
        EXPECT_GE(ran.load(), 1);
    }
}

TEST(ParallelFor, FirstOfSeveralExceptionsIsRethrown) {
    EXPECT_THROW(parallelFor(
                     100, [](std::int64_t) { throw std::runtime_error("every item fails"); }, 4),
                 std::runtime_error);
}

}  // namespace
}  // namespace lucent
