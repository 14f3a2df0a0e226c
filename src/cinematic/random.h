// Counter-based random numbers: each path's stream is a hash of (seed, pixel, sample), and each
// draw hashes the stream key with a running counter. Nothing depends on which thread traces a
// path, so images are identical for any thread count.
#pragma once

#include <cstdint>

namespace lucent::cinematic {

// SplitMix64's finaliser: a bijective 64-bit mix with full avalanche.
inline std::uint64_t mix64(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

class PathRandom {
public:
    PathRandom(std::uint32_t seed, std::uint64_t pixel, std::uint32_t sample)
        : key_(mix64(mix64((std::uint64_t(seed) << 32) ^ sample) ^
                     (pixel * 0x9E3779B97F4A7C15ull))) {}

    // Uniform in [0, 1): the top 24 bits, so 1 is never returned in float or double.
    double uniform() {
        return double(mix64(key_ + 0x9E3779B97F4A7C15ull * ++counter_) >> 40) * 0x1p-24;
    }

private:
    std::uint64_t key_;
    std::uint64_t counter_ = 0;
};

// The sample-th point of the R2 sequence (Roberts' additive recurrence on the plastic number),
// shifted per pixel (Cranley-Patterson rotation): low-discrepancy sub-pixel positions over the
// passes, decorrelated between pixels.
inline void r2Point(std::uint32_t sample, double shiftX, double shiftY, double& x, double& y) {
    constexpr double a1 = 0.7548776662466927;  // 1 / plastic number
    constexpr double a2 = 0.5698402909980532;  // its square
    x = shiftX + a1 * double(sample);
    y = shiftY + a2 * double(sample);
    x -= double(std::uint64_t(x));
    y -= double(std::uint64_t(y));
}

}  // namespace lucent::cinematic
