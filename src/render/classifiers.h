// Private to the render module: the classifiers that turn a sampled value into colour and
// opacity, the baked lookup table of float renders and the exact transfer functions of the
// reference.
#pragma once

#include <lucent/transfer/appearance.h>
#include <lucent/transfer/lookup_table.h>
#include <lucent/volume/sampling.h>

#include <array>
#include <cstddef>
#include <vector>

namespace lucent::render {

// The baked table repacked for the per-sample path: the opacities alone (16 KiB, stays in L1)
// decide first and the colour is read only for visible samples; both tables carry a copy of
// the last entry so that entry i + 1 always exists. Values equal BakedLookupTable::lookup.
class LutClassifier {
public:
    explicit LutClassifier(const transfer::BakedLookupTable& lut)
        : lower_(float(lut.lowerValue())),
          invBin_(lut.inverseBinWidth()),
          last_(float(lut.size() - 1)) {
        rgb_.reserve(lut.entries().size() + 1);
        alpha_.reserve(lut.entries().size() + 1);
        for (const auto& e : lut.entries()) {
            rgb_.push_back({e[0], e[1], e[2], 0.0f});
            alpha_.push_back(e[3]);
        }
        rgb_.push_back(rgb_.back());
        alpha_.push_back(alpha_.back());
    }

    // false for an invisible value (rgba untouched), else rgba = lookup(v).
    [[gnu::always_inline]] bool visible(float v, std::array<float, 4>& rgba) const {
        using L = Lanes<float>;
        int i;
        float f;
        tablePosition<L>(v, lower_, invBin_, last_, i, f);
        const float alpha = tableLerp<L>(alpha_.data(), i, 1, f);
        if (!(alpha > 0.0f))
            return false;
        const float* rgb = rgbTable() + 4 * i;
        rgba = {tableLerp<L>(rgb, 0, 4, f), tableLerp<L>(rgb, 1, 4, f), tableLerp<L>(rgb, 2, 4, f),
                alpha};
        return true;
    }

    // The tables for the SIMD shader (each with the guard entry).
    const float* alphaTable() const { return alpha_.data(); }
    const float* rgbTable() const { return rgb_.front().data(); }
    float lower() const { return lower_; }
    float inverseBinWidth() const { return invBin_; }
    float lastEntry() const { return last_; }

private:
    float lower_, invBin_, last_;
    std::vector<std::array<float, 4>> rgb_;
    std::vector<float> alpha_;
};

// The reference classifier: the transfer functions evaluated exactly in double.
struct ExactClassifier {
    const transfer::Appearance* appearance;
    double exponent;  // opacity correction exponent (1 = return the uncorrected opacity)
    std::array<double, 4> operator()(double v) const {
        const auto c = appearance->color.evaluate(v);
        const double alpha = appearance->scalarOpacity.evaluate(v);
        return {transfer::srgbToLinear(c[0]), transfer::srgbToLinear(c[1]),
                transfer::srgbToLinear(c[2]),
                exponent == 1.0 ? alpha : transfer::correctOpacity(alpha, exponent, 1.0)};
    }
    bool visible(double v, std::array<double, 4>& rgba) const {
        rgba = (*this)(v);
        return rgba[3] > 0.0;
    }
};

}  // namespace lucent::render
