// Shared by the VTK comparison programs: the same timing statistics and peak-memory readings
// `lucent bench` uses (apps/cli/bench_common.h, header-only), so the JSON compares line by line.
#pragma once

#include <chrono>

#include "../apps/cli/bench_common.h"

namespace bench {

using Stats = lucent::cli::TimingStats;
using lucent::cli::peakRssMb;
using lucent::cli::processCpuMs;
using lucent::cli::resetPeakRss;
using lucent::cli::summarize;

inline double nowMs() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace bench
