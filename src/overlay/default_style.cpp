#include <lucent/overlay/default_style.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace lucent::overlay {

namespace {

constexpr double kHighPercentile = 0.995;
constexpr double kLowFraction = 0.4;
constexpr int kBins = 4096;

// The magnitude below which `fraction` of the finite non-zero voxels' magnitudes lie, from a
// histogram over [0, top] (top > 0): exact to 1/kBins of top, in one pass and constant memory.
double magnitudePercentile(const Volume& volume, double top, double fraction) {
    std::vector<std::uint64_t> counts(kBins, 0);
    std::uint64_t n = 0;
    const double scale = double(kBins) / top;
    visitVoxels(volume, [&](auto span) {
        for (const auto raw : span) {
            const double m = std::fabs(double(raw));
            if (!(m > 0) || !std::isfinite(m))
                continue;
            ++counts[std::size_t(std::min(kBins - 1, int(m * scale)))];
            ++n;
        }
    });
    const auto wanted = std::uint64_t(std::ceil(fraction * double(n)));
    std::uint64_t below = 0;
    for (int b = 0; b < kBins; ++b) {
        below += counts[std::size_t(b)];
        if (below >= wanted)
            return double(b + 1) / scale;
    }
    return top;
}

}  // namespace

OverlayStyle defaultStyleFor(const Volume& volume) {
    OverlayStyle style;
    const ValueRange r = volume.range();
    style.colormap = r.min < 0 && r.max > 0 ? Colormap::TwoSided : Colormap::Hot;
    const double top = std::max(std::fabs(r.min), std::fabs(r.max));
    if (!(top > 0) || !std::isfinite(top)) {
        style.low = 0;
        style.high = 1;
        return style;
    }
    const double high = std::min(top, magnitudePercentile(volume, top, kHighPercentile));
    style.high = high > 0 ? high : top;
    style.low = kLowFraction * style.high;
    return style;
}

}  // namespace lucent::overlay
