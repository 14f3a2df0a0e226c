// Sampling a Volume in index space: nearest and trilinear interpolation (clamped to the edge
// voxels), and gradients by central differences, converted to world space.
//
// The typed samplers (`GridSampler<T, Real>`) are the fast path the renderer uses; the
// `Volume`-level functions below are convenience wrappers for tests and tools.
#pragma once

#include <lucent/core/math.h>
#include <lucent/volume/volume.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace lucent {

enum class Interpolation { Nearest, Trilinear };

// Reads voxels of type T at continuous index positions. Positions outside the grid are
// clamped to the edge voxels (so values are defined up to the half-voxel border of
// worldBounds()). Real is float (fast path) or double (reference renders).
template <class T, class Real>
class GridSampler {
public:
    GridSampler(const T* data, const Vec3i& dims)
        : data_(data),
          nx_(dims.x),
          ny_(dims.y),
          nz_(dims.z),
          strideY_(dims.x),
          strideZ_(dims.x * dims.y),
          maxX_(Real(dims.x - 1)),
          maxY_(Real(dims.y - 1)),
          maxZ_(Real(dims.z - 1)) {}

    Real voxel(std::int64_t i, std::int64_t j, std::int64_t k) const {
        return Real(data_[i + strideY_ * j + strideZ_ * k]);
    }

    Real nearest(Real x, Real y, Real z) const {
        const auto i = static_cast<std::int64_t>(std::clamp(x, Real(0), maxX_) + Real(0.5));
        const auto j = static_cast<std::int64_t>(std::clamp(y, Real(0), maxY_) + Real(0.5));
        const auto k = static_cast<std::int64_t>(std::clamp(z, Real(0), maxZ_) + Real(0.5));
        return voxel(i, j, k);
    }

    [[gnu::always_inline]] Real trilinear(Real x, Real y, Real z) const {
        x = std::clamp(x, Real(0), maxX_);
        y = std::clamp(y, Real(0), maxY_);
        z = std::clamp(z, Real(0), maxZ_);
        const auto i = static_cast<std::int64_t>(x);
        const auto j = static_cast<std::int64_t>(y);
        const auto k = static_cast<std::int64_t>(z);
        const Real fx = x - Real(i), fy = y - Real(j), fz = z - Real(k);
        // Neighbour offsets, zero on the last voxel of an axis (clamp to edge).
        const std::int64_t dx = i + 1 < nx_ ? 1 : 0;
        const std::int64_t dy = j + 1 < ny_ ? strideY_ : 0;
        const std::int64_t dz = k + 1 < nz_ ? strideZ_ : 0;
        const T* p = data_ + i + strideY_ * j + strideZ_ * k;
        const Real c00 = Real(p[0]) + fx * (Real(p[dx]) - Real(p[0]));
        const Real c10 = Real(p[dy]) + fx * (Real(p[dy + dx]) - Real(p[dy]));
        const Real c01 = Real(p[dz]) + fx * (Real(p[dz + dx]) - Real(p[dz]));
        const Real c11 = Real(p[dz + dy]) + fx * (Real(p[dz + dy + dx]) - Real(p[dz + dy]));
        const Real c0 = c00 + fy * (c10 - c00);
        const Real c1 = c01 + fy * (c11 - c01);
        return c0 + fz * (c1 - c0);
    }

    Real sample(Real x, Real y, Real z, Interpolation mode) const {
        return mode == Interpolation::Nearest ? nearest(x, y, z) : trilinear(x, y, z);
    }

    // Index-space gradient (value units per voxel) by central differences of the trilinear
    // field at +-1 voxel along each axis. Exact for fields linear in the index.
    Vec3<Real> gradientIndex(Real x, Real y, Real z) const {
        return {(trilinear(x + 1, y, z) - trilinear(x - 1, y, z)) * Real(0.5),
                (trilinear(x, y + 1, z) - trilinear(x, y - 1, z)) * Real(0.5),
                (trilinear(x, y, z + 1) - trilinear(x, y, z - 1)) * Real(0.5)};
    }

    // The same central differences as gradientIndex() (equal up to float rounding), computed
    // with one set of interpolation weights: the differences at the 8 corners of the cell,
    // trilinearly interpolated (32 voxel reads instead of 48, no per-evaluation clamping).
    // Cells next to the border take gradientIndex() (clamping).
    Vec3<Real> gradientIndexShared(Real x, Real y, Real z) const {
        if (!(x >= Real(1) && y >= Real(1) && z >= Real(1) && x < maxX_ - Real(1) &&
              y < maxY_ - Real(1) && z < maxZ_ - Real(1))) {
            return gradientIndex(x, y, z);
        }
        const auto i = static_cast<std::int64_t>(x);
        const auto j = static_cast<std::int64_t>(y);
        const auto k = static_cast<std::int64_t>(z);
        const Real fx = x - Real(i), fy = y - Real(j), fz = z - Real(k);
        const T* p = data_ + i + strideY_ * j + strideZ_ * k;
        const std::int64_t sy = strideY_, sz = strideZ_;
        Real gx[8], gy[8], gz[8];
        for (int c = 0; c < 8; ++c) {
            const std::int64_t o = (c & 1) + ((c >> 1) & 1) * sy + (c >> 2) * sz;
            gx[c] = Real(p[o + 1]) - Real(p[o - 1]);
            gy[c] = Real(p[o + sy]) - Real(p[o - sy]);
            gz[c] = Real(p[o + sz]) - Real(p[o - sz]);
        }
        auto tri = [&](const Real* g) {
            const Real c00 = g[0] + fx * (g[1] - g[0]);
            const Real c10 = g[2] + fx * (g[3] - g[2]);
            const Real c01 = g[4] + fx * (g[5] - g[4]);
            const Real c11 = g[6] + fx * (g[7] - g[6]);
            const Real c0 = c00 + fy * (c10 - c00);
            const Real c1 = c01 + fy * (c11 - c01);
            return c0 + fz * (c1 - c0);
        };
        return {tri(gx) * Real(0.5), tri(gy) * Real(0.5), tri(gz) * Real(0.5)};
    }

private:
    const T* data_;
    std::int64_t nx_, ny_, nz_, strideY_, strideZ_;
    Real maxX_, maxY_, maxZ_;
};

// Converts index-space gradients to world space. With A the linear part of worldFromIndex
// (direction * diag(spacing)), a field f(index) = g(world) has grad_world = A^{-T} grad_index.
struct GradientTransform {
    Mat3 worldFromIndexGradient;  // A^{-T}

    static GradientTransform forGeometry(const VolumeGeometry& geometry) {
        return {geometry.worldFromIndex().linear.inverse().transposed()};
    }
    Vec3d apply(const Vec3d& gIndex) const { return worldFromIndexGradient * gIndex; }
};

// Convenience wrappers on a Volume of any voxel type (slower: dispatch per call).
double sampleVolume(const Volume& volume, const Vec3d& pIndex, Interpolation mode);
// World-space gradient (value units per mm) at an index position.
Vec3d gradientWorld(const Volume& volume, const Vec3d& pIndex);

}  // namespace lucent
