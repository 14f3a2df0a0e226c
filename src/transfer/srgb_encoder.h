// Private: the table behind transfer::linearToSrgbByte, in a header so that the renderer's
// pixel encoder calls it inline (three calls per pixel; out of line it was 2.6% of a frame,
// docs/PERFORMANCE.md, issue 16).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace lucent::transfer {

// The byte is the number of thresholds (where the rounded code reaches k = 1..255) at or below
// c. A table over 4096 buckets of [0, 1] gives the count at the bucket's lower end, so at most
// a few thresholds are compared (a binary search mispredicts most of its eight branches).
class SrgbByteEncoder {
public:
    // The one table (built on first use, thread-safe).
    static const SrgbByteEncoder& instance();

    // lround(linearToSrgb(c) * 255); 0 for NaN and negatives.
    std::uint8_t operator()(double c) const {
        if (!(c > 0))
            return 0;
        if (c >= 1.0)
            return 255;
        const int bucket = static_cast<int>(c * kBuckets);
        std::size_t k = start_[std::size_t(bucket)];
        while (c >= thresholds_[k]) ++k;
        return static_cast<std::uint8_t>(k);
    }

private:
    SrgbByteEncoder();
    static constexpr int kBuckets = 4096;
    std::array<double, 256> thresholds_{};
    std::array<std::uint8_t, kBuckets> start_{};
};

}  // namespace lucent::transfer
