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

// The lane arithmetic the sampling and shading kernels are written once over: Lanes<R> works on
// one sample (R = float or double: the scalar path, the reference renderer and the tests), the
// AVX2 specialisation (src/render/lanes_avx2.h) on eight. min/max/select follow the x86 rules
// (min(a, b) = a < b ? a : b: NaN gives the second operand) so both paths agree on every input.
// Isa keeps the instantiations of differently compiled translation units apart.
template <class R, class Isa = void>
struct Lanes {
    using V = R;
    using I = int;
    using Mask = bool;
    static V set(double x) { return V(x); }
    static V add(V a, V b) { return a + b; }
    static V sub(V a, V b) { return a - b; }
    static V mul(V a, V b) { return a * b; }
    static V div(V a, V b) { return a / b; }
    static V fma(V a, V b, V c) { return a * b + c; }  // fused as the unit's -ffp-contract says
    static V min(V a, V b) { return a < b ? a : b; }
    static V max(V a, V b) { return a > b ? a : b; }
    static V abs(V a) { return std::abs(a); }
    static V sqrt(V a) { return std::sqrt(a); }
    static Mask greater(V a, V b) { return a > b; }
    static V keep(Mask m, V a) { return m ? a : V(0); }  // a where m, else 0
    static I truncate(V a) { return static_cast<int>(a); }
    static V toReal(I i) { return V(i); }
    static I addInt(I i, int k) { return i + k; }
    static I minInt(I i, int k) { return std::min(i, k); }
    static V gather(const float* table, I i) { return V(table[i]); }
};

// The kernels over Lanes (lerp, trilinear, gradient, table lookup, matrix product,
// Blinn-Phong): here for the baseline instruction set, and again inside each kernel namespace
// that targets another (src/render/lane_kernels.h).
#include <lucent/volume/lane_kernels.inc>

// Reads voxels of type T at continuous index positions. Positions outside the grid are
// clamped to the edge voxels (so values are defined up to the half-voxel border of
// worldBounds()). Real is float (fast path) or double (reference renders); Isa as Lanes'.
template <class T, class Real, class Isa = void>
class GridSampler {
public:
    using L = Lanes<Real, Isa>;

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

    // Forced inline (also sample and gradientIndexShared): the AVX2 kernels are compiled under
    // a target pragma, and GCC inlines these baseline functions there only when told to.
    [[gnu::always_inline]] Real nearest(Real x, Real y, Real z) const {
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
        const Real c[8] = {Real(p[0]),  Real(p[dx]),      Real(p[dy]),      Real(p[dy + dx]),
                           Real(p[dz]), Real(p[dz + dx]), Real(p[dz + dy]), Real(p[dz + dy + dx])};
        return trilinearCorners<L>(c, fx, fy, fz);
    }

    [[gnu::always_inline]] Real sample(Real x, Real y, Real z, Interpolation mode) const {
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
    [[gnu::always_inline]] Vec3<Real> gradientIndexShared(Real x, Real y, Real z) const {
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
        Real g[3][8];
        for (int c = 0; c < 8; ++c) {
            const std::int64_t o = (c & 1) + ((c >> 1) & 1) * sy + (c >> 2) * sz;
            g[0][c] = Real(p[o + 1]) - Real(p[o - 1]);
            g[1][c] = Real(p[o + sy]) - Real(p[o - sy]);
            g[2][c] = Real(p[o + sz]) - Real(p[o - sz]);
        }
        Real out[3];
        gradientFromCornerDifferences<L>(g, fx, fy, fz, out);
        return {out[0], out[1], out[2]};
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
