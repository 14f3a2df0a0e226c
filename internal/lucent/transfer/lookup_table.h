// A baked RGBA lookup table for fast classification: colour (linear-light RGB) and opacity
// already corrected for the sample distance, alpha' = 1 - (1 - alpha)^(step / referenceStep)
// (DESIGN.md), sampled at `size` evenly spaced values over the transfer functions' domain and
// read with linear interpolation (clamped outside, as the functions are).
#pragma once

#include <lucent/transfer/appearance.h>

#include <array>
#include <cmath>
#include <vector>

namespace lucent::transfer {

class BakedLookupTable {
public:
    static constexpr int kDefaultSize = 4096;

    BakedLookupTable() = default;
    static BakedLookupTable bake(const Appearance& appearance,
                                 double stepMm,
                                 int size = kDefaultSize);

    double lowerValue() const { return lower_; }
    double upperValue() const { return upper_; }
    int size() const { return static_cast<int>(rgba_.size()); }
    // The value spacing between entries.
    double binWidth() const { return size() > 1 ? (upper_ - lower_) / (size() - 1) : 0; }

    // RGBA at value v: r, g, b linear light, a opacity for one step. NaN reads entry 0.
    std::array<float, 4> lookup(float v) const {
        float t = (v - float(lower_)) * invBin_;
        if (!(t > 0.0f))
            t = 0.0f;
        const float last = float(rgba_.size() - 1);
        if (t >= last)
            t = last;
        const auto i = static_cast<std::size_t>(t);
        const std::size_t j = i + 1 < rgba_.size() ? i + 1 : i;
        const float f = t - float(i);
        const auto& a = rgba_[i];
        const auto& b = rgba_[j];
        return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]),
                a[3] + f * (b[3] - a[3])};
    }
    float opacity(float v) const { return lookup(v)[3]; }

    // The entries (entry i at lowerValue() + i * binWidth()) and the scale from values to
    // entry positions, for classifiers that repack the table.
    const std::vector<std::array<float, 4>>& entries() const { return rgba_; }
    float inverseBinWidth() const { return invBin_; }

private:
    double lower_ = 0, upper_ = 1;
    float invBin_ = 1;
    std::vector<std::array<float, 4>> rgba_;
};

// Opacity correction for a step of `stepMm` when `alpha` is defined per `referenceStepMm`.
inline double correctOpacity(double alpha, double stepMm, double referenceStepMm) {
    if (alpha <= 0)
        return 0;
    if (alpha >= 1)
        return 1;
    return 1.0 - std::pow(1.0 - alpha, stepMm / referenceStepMm);
}

}  // namespace lucent::transfer
