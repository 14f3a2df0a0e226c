// The kernels for any CPU (the scalar ones; no SIMD filter or shader), and the CPU check.
#include <atomic>

#include "render/kernels.h"

#define LUCENT_ISA portable
#define LUCENT_ISA_AVX2 0
#include "render/kernels.inc"

namespace lucent::render {

bool cpuHasAvx2() {
#if defined(__x86_64__)
    static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return has;
#else
    return false;
#endif
}

namespace {
std::atomic<bool> perChunkAlways{false};
}  // namespace

bool simdPerChunkAddressing() {
    return perChunkAlways.load(std::memory_order_relaxed);
}

void setSimdPerChunkAddressing(bool always) {
    perChunkAlways.store(always, std::memory_order_relaxed);
}

}  // namespace lucent::render
