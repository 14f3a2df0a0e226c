// Shared by the VTK comparison programs: timing statistics and peak memory, printed as the same
// JSON keys `lucent bench` uses so the two can be compared line by line.
#pragma once

#include <algorithm>
#include <chrono>
#include <fstream>
#include <string>
#include <vector>

namespace bench {

struct Stats {
    double medianMs = 0, minMs = 0, maxMs = 0;
};

inline Stats summarize(std::vector<double> ms) {
    Stats s;
    if (ms.empty()) return s;
    std::sort(ms.begin(), ms.end());
    const std::size_t n = ms.size();
    s.medianMs = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
    s.minMs = ms.front();
    s.maxMs = ms.back();
    return s;
}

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

inline void resetPeakRss() {
    std::ofstream clear("/proc/self/clear_refs");
    clear << "5";
}

inline double nowMs() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace bench
