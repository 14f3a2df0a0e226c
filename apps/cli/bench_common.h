// Timing statistics and peak memory for `lucent bench`.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

namespace lucent::cli {

struct TimingStats {
    double medianMs = 0, minMs = 0, maxMs = 0, meanMs = 0;
};

inline TimingStats summarize(std::vector<double> ms) {
    TimingStats s;
    if (ms.empty())
        return s;
    std::sort(ms.begin(), ms.end());
    const std::size_t n = ms.size();
    s.medianMs = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
    s.minMs = ms.front();
    s.maxMs = ms.back();
    double sum = 0;
    for (double v : ms) sum += v;
    s.meanMs = sum / double(n);
    return s;
}

// CPU time of the whole process (all threads), milliseconds: less sensitive than wall time to
// other load on a shared machine.
inline double processCpuMs() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

// The process's peak resident set (VmHWM) in MiB, from /proc/self/status.
inline double peakRssMb() {
    std::ifstream status("/proc/self/status");
    std::string key;
    while (status >> key) {
        if (key == "VmHWM:") {
            double kb = 0;
            status >> kb;
            return kb / 1024.0;
        }
        std::getline(status, key);
    }
    return 0;
}

// Resets the VmHWM counter so a measurement's peak excludes earlier work (Linux >= 4.0).
inline void resetPeakRss() {
    std::ofstream clear("/proc/self/clear_refs");
    clear << "5";
}

class Stopwatch {
public:
    Stopwatch() : start_(std::chrono::steady_clock::now()) {}
    double elapsedMs() const {
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
            .count();
    }

private:
    std::chrono::steady_clock::time_point start_;
};

}  // namespace lucent::cli
