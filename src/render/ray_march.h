// Private to the render module: what the per-ray kernels (composite.h, projection.h,
// isosurface.h) share: one ray's part inside the volume (RaySegment), and the frame's sampler,
// classifier, SIMD kernels and skipping levels with the steps built on them (RayMarch): the
// sample lattice, values and gradients, shading, and the brick walk that hands a kernel the
// samples of the bricks it does not skip.
#pragma once

#include <lucent/volume/sampling.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>
#include <utility>

#include "render/appearance_tables.h"
#include "render/brick_walk.h"
#include "render/classifiers.h"
#include "render/isa.h"
#include "render/kernels.h"
#include "render/lane_kernels.h"
#include "render/prepared.h"
#include "render/simd_filter.h"
#include "render/simd_shade.h"

namespace lucent::render::LUCENT_ISA {

// A ray's part inside the volume: samples at s = (i + offset) * dt for s in [0, len).
template <class Real>
struct RaySegment {
    using V3 = Vec3<Real>;
    V3 o, d;  // entry point and direction per mm, index space
    Real len = 0, dt = 0, offset = 0;
    WalkRay walk;       // the same in double, for the brick walks
    double invDt = 1;   // 1 / dt
    double eps = 0;     // the margin of RayMarch::samplesOf
    V3 light;           // unit, towards the light (headlight), world space
    Real cueStart = 0;  // depth cueing: the entry's distance from Prepared::depthCueNearMm
};

template <class Real, class T, class Cls>
struct RayMarch {
    using V3 = Vec3<Real>;
    using Segment = RaySegment<Real>;
    using L = Lanes<Real>;
    static constexpr bool kFast = std::is_same_v<Real, float>;
    static constexpr bool kFilter = kFast && kHaveSimdFilter && kSimdFilterVoxel<T>;
    struct NoFilter {};

    RayMarch(const Prepared& p, const T* data, const Cls& c)
        : prep(p), sampler(data, p.dims), cls(c) {
        if (p.smoothed)
            smoothSampler.emplace(p.smoothed, p.dims);
        if constexpr (kFilter) {
            if (p.simd && p.interpolation == Interpolation::Trilinear &&
                !p.tables->visibility.flags.empty() &&
                SimdFilter<T>::usable(p.dims, chunkSlices(p))) {
                filter.emplace(data, p.dims, p.tables->visibility, p.bricks,
                               simdPerChunkAddressing());
                if constexpr (std::is_same_v<Cls, LutClassifier>) {
                    // A smoothed gradient leaves the visible lanes to the scalar path.
                    if (!p.gradientOpacity && !p.smoothed && p.dims.x >= 4 && p.dims.y >= 4 &&
                        p.dims.z >= 4) {
                        shading = simdShading(p, c);
                        shader.emplace(*filter, p.dims, shading);
                    }
                }
            }
        }
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 3; ++k) g[r][k] = Real(p.gradientWorldFromIndex.m[r][k]);
        }
        invDt = 1.0 / double(Real(p.stepMm));
        if (p.grid) {
            const Vec3i size = p.grid->brickSize();
            constexpr int k = AppearanceTables::kMacro;
            const double brick[3] = {double(size.x), double(size.y), double(size.z)};
            const double macro[3] = {brick[0] * k, brick[1] * k, brick[2] * k};
            brickLevel.set(brick);
            macroLevel.set(macro);
            nb = p.grid->brickDims();
        }
    }

    // The most slices 8 consecutive samples of a ray touch: the rays' index-space direction
    // is indexFromWorld's linear part times a unit vector, so its z is at most that row's
    // norm (with a margin for rounding).
    static double chunkSlices(const Prepared& p) {
        const auto& m = p.indexFromWorld.linear.m;
        const double rowZ = std::sqrt(m[2][0] * m[2][0] + m[2][1] * m[2][1] + m[2][2] * m[2][2]);
        return 8 * p.stepMm * rowZ * 1.01 + 2;
    }

    V3 at(const Segment& c, Real s) const { return c.o + c.d * s; }
    Real value(const V3& p) const { return sampler.sample(p.x, p.y, p.z, prep.interpolation); }
    Real sLattice(const Segment& c, std::int64_t i) const { return (Real(i) + c.offset) * c.dt; }

    V3 gradientWorld(const V3& p) const {
        // Float renders share the interpolation weights between the three differences; the
        // double reference keeps the six independent trilinear evaluations.
        const V3 gi = smoothSampler ? (kFast ? smoothSampler->gradientIndexShared(p.x, p.y, p.z)
                                             : smoothSampler->gradientIndex(p.x, p.y, p.z))
                                    : (kFast ? sampler.gradientIndexShared(p.x, p.y, p.z)
                                             : sampler.gradientIndex(p.x, p.y, p.z));
        const Real in[3] = {gi.x, gi.y, gi.z};
        Real out[3];
        transformLanes<L>(g, in, out);
        return {out[0], out[1], out[2]};
    }

    std::int64_t brickOf(const V3& p, std::int64_t& bx, std::int64_t& by, std::int64_t& bz) const {
        const double* inv = brickLevel.invEdge;
        bx = std::clamp<std::int64_t>(static_cast<std::int64_t>(p.x * Real(inv[0])), 0, nb.x - 1);
        by = std::clamp<std::int64_t>(static_cast<std::int64_t>(p.y * Real(inv[1])), 0, nb.y - 1);
        bz = std::clamp<std::int64_t>(static_cast<std::int64_t>(p.z * Real(inv[2])), 0, nb.z - 1);
        return bx + nb.x * (by + nb.y * bz);
    }

    // The lattice index of the first sample past the brick containing sample i.
    std::int64_t nextAfterBrick(
        const Segment& c, std::int64_t i, std::int64_t bx, std::int64_t by, std::int64_t bz) const {
        const Real s = sLattice(c, i);
        const V3 p = at(c, s);
        Real exit = std::numeric_limits<Real>::infinity();
        const std::int64_t b[3] = {bx, by, bz};
        const std::int64_t n[3] = {nb.x, nb.y, nb.z};
        for (int a = 0; a < 3; ++a) {
            const Real d = c.d[a];
            const Real edge = Real(brickLevel.edge[a]);
            if (d > Real(0) && b[a] + 1 < n[a])
                exit = std::min(exit, (Real(b[a] + 1) * edge - p[a]) / d);
            if (d < Real(0) && b[a] > 0)
                exit = std::min(exit, (Real(b[a]) * edge - p[a]) / d);
        }
        if (!(exit < c.len))
            return std::numeric_limits<std::int64_t>::max();
        const auto next = static_cast<std::int64_t>(std::ceil((s + exit) / c.dt - c.offset));
        return std::max(i + 1, next);
    }

    // Blinn-Phong with a headlight (h = l), two-sided, faded in with the gradient magnitude
    // (weightScale = 1 / the magnitude of full shading).
    V3 shadeWith(const V3& rgb, const V3& gw, const V3& light, Real weightScale) const {
        const Real gwIn[3] = {gw.x, gw.y, gw.z}, lightIn[3] = {light.x, light.y, light.z};
        Real out[3] = {rgb.x, rgb.y, rgb.z};
        const PhongTerms k{prep.ambient, prep.diffuse, prep.specular};
        blinnPhong<L>(
            gwIn, lightIn, weightScale, k, [&](Real ndl) { return specularPow(ndl); }, out);
        return {out[0], out[1], out[2]};
    }

    // ndl^specularPower: from the table for float renders, std::pow for the reference.
    Real specularPow(Real ndl) const {
        if constexpr (kFast) {
            return specularFromTable<L>(prep.tables->specularTable.data(),
                                        AppearanceTables::kSpecularTableSize, ndl);
        } else {
            return std::pow(ndl, Real(prep.specularPower));
        }
    }

    // Samples i = 0 .. count-1 lie at s_i = (i + offset) * dt < len (the float lattice).
    std::int64_t sampleCount(const Segment& c) const {
        auto n = static_cast<std::int64_t>(std::ceil(double(c.len) * c.invDt - double(c.offset)));
        n = std::max<std::int64_t>(n, 0);
        while (n > 0 && !(sLattice(c, n - 1) < c.len)) --n;
        while (sLattice(c, n) < c.len) ++n;
        return n;
    }

    // The lattice samples of a brick crossed over [tIn, tOut], widened by a small margin at
    // both ends so that samples whose float position falls into it (versus the double
    // traversal) are never lost: [i0, i1) within [0, count).
    std::pair<std::int64_t, std::int64_t> samplesOf(const Segment& c,
                                                    double tIn,
                                                    double tOut,
                                                    std::int64_t count) const {
        const double off = double(c.offset), len = double(c.len), eps = c.eps;
        const std::int64_t i0 = std::clamp<std::int64_t>(
            static_cast<std::int64_t>(std::ceil((tIn - eps) * c.invDt - off)), 0, count);
        std::int64_t i1 = count;
        if (tOut + eps < len) {
            i1 = std::clamp<std::int64_t>(
                static_cast<std::int64_t>(std::ceil((tOut + eps) * c.invDt - off)), i0, count);
        }
        return {i0, i1};
    }

    // All bricks along the ray, in ray order (no coarse level).
    CellWalk bricksAlong(const Segment& c) const {
        const std::int64_t n[3] = {nb.x, nb.y, nb.z};
        const std::int64_t zero[3] = {0, 0, 0}, hi[3] = {n[0] - 1, n[1] - 1, n[2] - 1};
        return CellWalk(c.walk, brickLevel, n, zero, hi, 0.0, double(c.len));
    }

    // The samples of the bricks a kernel keeps, in ray order, each at most once: coarse cells
    // for which skipMacro(cell) holds and bricks for which skip(brick) holds are stepped over,
    // the others' samples run as range(i0, i1) (false stops the ray).
    template <class SkipMacro, class Skip, class Range>
    void traverseBricks(const Segment& c,
                        std::int64_t count,
                        SkipMacro&& skipMacro,
                        Skip&& skip,
                        Range&& range) const {
        // Consecutive kept bricks run as one range [pendingLo, iNext): fewer part-filled
        // 8-sample chunks, the same samples.
        constexpr std::int64_t kMaxPending = 64;
        std::int64_t iNext = 0, pendingLo = 0;
        auto flush = [&] {
            const bool go = iNext > pendingLo ? range(pendingLo, iNext) : true;
            pendingLo = iNext;
            return go;
        };
        BrickWalk walk(c.walk, brickLevel, macroLevel, nb, prep.tables->macroDims,
                       AppearanceTables::kMacro, double(c.len), skipMacro);
        WalkSegment b;
        while (walk.next(b)) {
            if (skip(b.cell))
                continue;
            auto [i0, i1] = samplesOf(c, b.tIn, b.tOut, count);
            i0 = std::max(i0, iNext);
            if (i1 > i0) {
                if (i0 != iNext && !flush())
                    return;
                pendingLo = i0 == iNext ? pendingLo : i0;
                iNext = i1;
                // Run long stretches early: the ray may end (opaque) well before the run does.
                if (iNext - pendingLo >= kMaxPending && !flush())
                    return;
            }
            if (iNext >= count)
                break;
        }
        flush();
    }

    static SimdShading simdShading(const Prepared& p, const LutClassifier& c) {
        SimdShading s;
        s.alpha = c.alphaTable();
        s.rgb = c.rgbTable();
        s.lower = c.lower();
        s.invBin = c.inverseBinWidth();
        s.last = c.lastEntry();
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 3; ++k)
                s.gradientWorldFromIndex[r][k] = float(p.gradientWorldFromIndex.m[r][k]);
        }
        s.shading = p.shading;
        s.phong = {float(p.ambient), float(p.diffuse), float(p.specular)};
        s.specularTable = p.tables->specularTable.data();
        s.specularTableSize = AppearanceTables::kSpecularTableSize;
        if (!p.tables->preintegration.empty())
            s.preintegration = &p.tables->preintegration;
        return s;
    }

    const Prepared& prep;
    GridSampler<T, Real> sampler;
    std::optional<GridSampler<float, Real>> smoothSampler;  // Prepared::smoothed, if any
    const Cls& cls;
    // The SIMD kernels (16-bit voxels, float renders, trilinear): the visibility filter, and
    // the shader of its visible lanes (LutClassifier, no gradient opacity).
    std::optional<std::conditional_t<kFilter, SimdFilter<T>, NoFilter>> filter;
    std::conditional_t<kFilter, SimdShading, NoFilter> shading;
    std::optional<std::conditional_t<kFilter, SimdShader<T>, NoFilter>> shader;
    Real g[3][3];                      // gradientWorldFromIndex
    WalkLevel brickLevel, macroLevel;  // cell edges of the bricks and the coarse cells (voxels)
    double invDt = 1;                  // 1 / the sample distance (as the rays' float step)
    Vec3i nb{1, 1, 1};                 // bricks per axis
};

}  // namespace lucent::render::LUCENT_ISA
