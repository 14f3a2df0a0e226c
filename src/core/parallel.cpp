#include <lucent/core/parallel.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace lucent {

int defaultThreadCount() {
    const unsigned n = std::thread::hardware_concurrency();
    return n == 0 ? 1 : static_cast<int>(n);
}

namespace {

// One thread's share of the items, [lo, hi), in one word so that its owner (taking from the
// front) and threads that ran out of their own (taking from the back) agree without a lock.
struct alignas(64) Share {
    std::atomic<std::uint64_t> range{0};

    static std::uint64_t pack(std::uint64_t lo, std::uint64_t hi) { return lo | hi << 32; }

    bool take(bool front, std::int64_t& item) {
        std::uint64_t r = range.load(std::memory_order_relaxed);
        for (;;) {
            const std::uint64_t lo = r & 0xffffffffu, hi = r >> 32;
            if (lo >= hi)
                return false;
            const std::uint64_t rest = front ? pack(lo + 1, hi) : pack(lo, hi - 1);
            if (range.compare_exchange_weak(r, rest, std::memory_order_relaxed)) {
                item = static_cast<std::int64_t>(front ? lo : hi - 1);
                return true;
            }
        }
    }

    std::uint64_t left() const {
        const std::uint64_t r = range.load(std::memory_order_relaxed), lo = r & 0xffffffffu,
                            hi = r >> 32;
        return hi > lo ? hi - lo : 0;
    }
};

// Runs worker(t) for t in 0..n-1, worker(0) on the calling thread, and returns when every
// thread has finished: the workers refer to the caller's locals (the shares), which must
// outlive them. A thread the system refuses (std::system_error, e.g. a process or memory
// limit) is not an error: the threads already running, and the caller's, take over its
// share, so fewer threads only make the loop slower.
template <class Worker>
void runOnThreads(int n, const Worker& worker) {
    std::vector<std::thread> threads;
    threads.reserve(static_cast<std::size_t>(n - 1));
    for (int t = 1; t < n; ++t) {
        try {
            threads.emplace_back(worker, t);
        } catch (const std::system_error&) {
            break;
        }
    }
    worker(0);
    for (auto& t : threads) t.join();
}

// The first exception fn throws on any thread, rethrown on the caller's thread after every
// thread has joined (std::bad_alloc reaches the caller instead of std::terminate).
class FirstException {
public:
    template <class F>
    void run(F&& f) noexcept {
        try {
            f();
        } catch (...) {
            std::lock_guard<std::mutex> lock(mutex_);
            if (!error_)
                error_ = std::current_exception();
        }
    }
    void rethrow() const {
        if (error_)
            std::rethrow_exception(error_);
    }

private:
    std::mutex mutex_;
    std::exception_ptr error_;
};

}  // namespace

void parallelFor(std::int64_t count, const std::function<void(std::int64_t)>& fn, int nThreads) {
    if (count <= 0)
        return;
    if (nThreads <= 0)
        nThreads = defaultThreadCount();
    nThreads = static_cast<int>(std::min<std::int64_t>(nThreads, count));
    if (nThreads == 1) {
        for (std::int64_t i = 0; i < count; ++i) fn(i);
        return;
    }
    FirstException failure;
    if (count <= std::int64_t(0xffffffffu)) {
        // Each thread runs a contiguous share of the items front to back, so the items it runs
        // one after another are neighbours (image tiles side by side share cache lines: 2-5%
        // of a CT frame against handing out the next item to whichever thread asks); one that
        // is done takes items from the back of the share with the most left.
        std::vector<Share> shares(static_cast<std::size_t>(nThreads));
        for (int t = 0; t < nThreads; ++t) {
            const auto lo = std::uint64_t(count * t / nThreads),
                       hi = std::uint64_t(count * (t + 1) / nThreads);
            shares[std::size_t(t)].range.store(Share::pack(lo, hi), std::memory_order_relaxed);
        }
        auto work = [&](int t) {
            std::int64_t i;
            while (shares[std::size_t(t)].take(true, i)) fn(i);
            for (;;) {
                Share* most = nullptr;
                for (auto& s : shares) {
                    if (s.left() > 0 && (!most || s.left() > most->left()))
                        most = &s;
                }
                if (!most)
                    return;
                if (most->take(false, i))
                    fn(i);
            }
        };
        runOnThreads(nThreads, [&](int t) { failure.run([&] { work(t); }); });
    } else {  // more items than a share's 32-bit bounds hold: the next item to whoever asks
        std::atomic<std::int64_t> next{0};
        auto worker = [&](int) {
            failure.run([&] {
                for (std::int64_t i = next.fetch_add(1); i < count; i = next.fetch_add(1)) fn(i);
            });
        };
        runOnThreads(nThreads, worker);
    }
    failure.rethrow();
}

}  // namespace lucent
