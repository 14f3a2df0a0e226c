#include <algorithm>
#include <atomic>
#include <lucent/core/parallel.h>
#include <thread>
#include <vector>

namespace lucent {

int defaultThreadCount() {
    const unsigned n = std::thread::hardware_concurrency();
    return n == 0 ? 1 : static_cast<int>(n);
}

void parallelFor(std::int64_t count, const std::function<void(std::int64_t)>& fn, int nThreads) {
    if (count <= 0) return;
    if (nThreads <= 0) nThreads = defaultThreadCount();
    nThreads = static_cast<int>(std::min<std::int64_t>(nThreads, count));
    if (nThreads == 1) {
        for (std::int64_t i = 0; i < count; ++i) fn(i);
        return;
    }
    std::atomic<std::int64_t> next{0};
    auto worker = [&] {
        for (std::int64_t i = next.fetch_add(1); i < count; i = next.fetch_add(1)) fn(i);
    };
    std::vector<std::thread> threads;
    threads.reserve(static_cast<std::size_t>(nThreads - 1));
    for (int t = 1; t < nThreads; ++t) threads.emplace_back(worker);
    worker();
    for (auto& t : threads) t.join();
}

}  // namespace lucent
