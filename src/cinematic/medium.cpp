#include "medium.h"

#include <bit>

namespace lucent::cinematic {

MediumTables::MediumTables(const transfer::Appearance& appearance,
                           ValueRange range,
                           double densityScale) {
    const double lo = range.min;
    const double hi = range.max > range.min ? range.max : range.min + 1;
    const double step = (hi - lo) / double(kEntries - 1);
    v0_ = float(lo);
    invStep_ = float(1.0 / step);
    sigma_.resize(kEntries);
    albedo_.resize(3 * std::size_t(kEntries));
    // Opacity a per reference step d composites like an extinction of -ln(1 - a) / d per mm.
    const double perMm = densityScale / appearance.referenceStepMm;
    double firstVisible = 0, lastVisible = 0;
    bool anyVisible = false;
    for (int i = 0; i < kEntries; ++i) {
        const double v = lo + step * i;
        const double a = std::clamp(appearance.scalarOpacity.evaluate(v), 0.0, kMaxOpacity);
        sigma_[std::size_t(i)] = float(-std::log1p(-a) * perMm);
        const auto c = appearance.color.evaluate(v);
        for (int k = 0; k < 3; ++k)
            albedo_[3 * std::size_t(i) + std::size_t(k)] =
                float(transfer::srgbToLinear(std::clamp(c[std::size_t(k)], 0.0, 1.0)));
        if (a > 0) {
            if (!anyVisible)
                firstVisible = v;
            lastVisible = v;
            anyVisible = true;
        }
    }
    visibleSpan_ = anyVisible ? std::max(lastVisible - firstVisible, step) : hi - lo;
    sparseMax_.push_back(sigma_);
    sparseMin_.push_back(sigma_);
    for (std::size_t w = 1; 2 * w <= sigma_.size(); w *= 2) {
        const auto &hiRow = sparseMax_.back(), &loRow = sparseMin_.back();
        std::vector<float> hiNext(hiRow.size() - w), loNext(hiRow.size() - w);
        for (std::size_t i = 0; i < hiNext.size(); ++i) {
            hiNext[i] = std::max(hiRow[i], hiRow[i + w]);
            loNext[i] = std::min(loRow[i], loRow[i + w]);
        }
        sparseMax_.push_back(std::move(hiNext));
        sparseMin_.push_back(std::move(loNext));
    }
}

float MediumTables::rangeOf(float lo, float hi, const Sparse& table, bool isMax) const {
    auto index = [&](float v, bool up) {
        const float x = position(v);
        return std::size_t(up ? std::ceil(x) : std::floor(x));
    };
    const std::size_t a = index(lo, false), b = std::max(a, index(hi, true));
    const auto span = b - a + 1;
    const auto k = std::size_t(std::bit_width(span) - 1);
    const auto& row = table[k];
    const float x = row[a], y = row[b + 1 - (std::size_t(1) << k)];
    return isMax ? std::max(x, y) : std::min(x, y);
}

}  // namespace lucent::cinematic
