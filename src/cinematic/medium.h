// The participating medium a path tracer sees in a volume: extinction (per mm) and albedo
// (linear RGB) from the transfer function, sampled trilinearly in index space, and a majorant
// that bounds the extinction over each brick of a min/max grid (delta tracking's proposal).
#pragma once

#include <lucent/cinematic/cinematic.h>
#include <lucent/transfer/appearance.h>
#include <lucent/volume/min_max_grid.h>
#include <lucent/volume/sampling.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace lucent::cinematic {

// Value -> extinction and albedo tables over a value interval, and range maxima of the
// extinction for the majorants.
class MediumTables {
public:
    static constexpr int kEntries = 4096;

    MediumTables(const transfer::Appearance& appearance, ValueRange range, double densityScale);

    float sigma(float value) const {
        const float x = position(value);
        const int i = std::min(int(x), kEntries - 2);
        const float f = x - float(i);
        return sigma_[std::size_t(i)] + f * (sigma_[std::size_t(i) + 1] - sigma_[std::size_t(i)]);
    }
    std::array<float, 3> albedo(float value) const {
        const float x = position(value);
        const auto i = std::size_t(x + 0.5f);
        return {albedo_[3 * i], albedo_[3 * i + 1], albedo_[3 * i + 2]};
    }
    // The largest extinction any value in [lo, hi] has (the tables interpolate linearly, so
    // the maximum over the entries spanning the interval bounds it).
    float maxSigma(float lo, float hi) const { return rangeOf(lo, hi, sparseMax_, true); }
    // The smallest extinction of the values in [lo, hi]: residual ratio tracking's control.
    float minSigma(float lo, float hi) const { return rangeOf(lo, hi, sparseMin_, false); }
    // The widest span of values with any extinction (for the surface-gradient default).
    double visibleSpan() const { return visibleSpan_; }

private:
    // The table position of a value, clamped to the table; NaN (float volumes) reads entry 0.
    float position(float value) const {
        const float x = (value - v0_) * invStep_;
        return x > 0 ? (x < float(kEntries - 1) ? x : float(kEntries - 1)) : 0.0f;
    }

    using Sparse = std::vector<std::vector<float>>;
    float rangeOf(float lo, float hi, const Sparse& table, bool isMax) const;

    float v0_ = 0, invStep_ = 1;
    std::vector<float> sigma_, albedo_;
    // sparseMax_[k][i]: max of sigma_[i .. i + 2^k - 1]; sparseMin_ the min.
    Sparse sparseMax_, sparseMin_;
    double visibleSpan_ = 0;
};

// The volume as a medium: a typed sampler, its tables and the per-brick majorants.
template <class T>
class Medium {
public:
    Medium(const Volume& volume,
           const MediumTables& tables,
           const MinMaxGrid& grid,
           double gradientFactorMax,
           const transfer::PiecewiseFunction* gradientOpacity)
        : sampler_(volume.voxels<T>().data(), volume.dims()),
          tables_(tables),
          gradient_(GradientTransform::forGeometry(volume.geometry())),
          gradientOpacity_(gradientOpacity),
          brickSize_(grid.brickSize()),
          brickDims_(grid.brickDims()) {
        majorant_.resize(std::size_t(grid.brickCount()));
        minorant_.resize(std::size_t(grid.brickCount()));
        for (std::int64_t b = 0; b < grid.brickCount(); ++b) {
            const float lo = grid.minValue(b), hi = grid.maxValue(b);
            majorant_[std::size_t(b)] = float(tables.maxSigma(lo, hi) * gradientFactorMax);
            // With a gradient opacity the extinction can fall to zero anywhere.
            minorant_[std::size_t(b)] = gradientOpacity ? 0.0f : tables.minSigma(lo, hi);
        }
        findOccupiedBox(volume.dims());
    }

    float value(const Vec3d& p) const {
        return sampler_.trilinear(float(p.x), float(p.y), float(p.z));
    }
    // Extinction at an index position (with the gradient opacity when the appearance has one).
    float sigma(const Vec3d& p, float& valueOut) const {
        valueOut = value(p);
        float s = tables_.sigma(valueOut);
        if (gradientOpacity_ && s > 0)
            s *= float(gradientOpacity_->evaluate(length(gradientWorld(p))));
        return s;
    }
    std::array<float, 3> albedo(float v) const { return tables_.albedo(v); }
    // World-space gradient (value units per mm) at an index position.
    Vec3d gradientWorld(const Vec3d& p) const {
        const auto g = sampler_.gradientIndex(float(p.x), float(p.y), float(p.z));
        return gradient_.apply({double(g.x), double(g.y), double(g.z)});
    }

    const Vec3i& brickSize() const { return brickSize_; }
    const Vec3i& brickDims() const { return brickDims_; }
    // Bounds of the extinction over a brick: majorant >= sigma >= minorant everywhere in it.
    float majorant(const Vec3i& b) const { return majorant_[brickIndex(b)]; }
    float minorant(const Vec3i& b) const { return minorant_[brickIndex(b)]; }

    // The index-space box of the bricks with any extinction (empty when none); rays are
    // clipped to it, so the air around a head costs no brick steps.
    const Vec3d& occupiedLower() const { return occupiedLower_; }
    const Vec3d& occupiedUpper() const { return occupiedUpper_; }

private:
    void findOccupiedBox(const Vec3i& dims) {
        Vec3i lo = brickDims_, hi{-1, -1, -1};
        for (std::int64_t z = 0; z < brickDims_.z; ++z)
            for (std::int64_t y = 0; y < brickDims_.y; ++y)
                for (std::int64_t x = 0; x < brickDims_.x; ++x) {
                    if (!(majorant({x, y, z}) > 0))
                        continue;
                    lo = {std::min(lo.x, x), std::min(lo.y, y), std::min(lo.z, z)};
                    hi = {std::max(hi.x, x), std::max(hi.y, y), std::max(hi.z, z)};
                }
        for (int a = 0; a < 3; ++a) {
            // The first and last bricks reach the half-voxel border (BrickDda).
            occupiedLower_[a] = lo[a] == 0 ? -0.5 : double(lo[a] * brickSize_[a]);
            occupiedUpper_[a] = hi[a] >= brickDims_[a] - 1 ? double(dims[a]) - 0.5
                                                           : double((hi[a] + 1) * brickSize_[a]);
        }
    }

    std::size_t brickIndex(const Vec3i& b) const {
        return std::size_t(b.x + brickDims_.x * (b.y + brickDims_.y * b.z));
    }

    GridSampler<T, float> sampler_;
    const MediumTables& tables_;
    GradientTransform gradient_;
    const transfer::PiecewiseFunction* gradientOpacity_;
    Vec3i brickSize_, brickDims_;
    std::vector<float> majorant_, minorant_;
    Vec3d occupiedLower_, occupiedUpper_;
};

}  // namespace lucent::cinematic
