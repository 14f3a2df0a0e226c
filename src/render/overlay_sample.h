// Private to the render module: the fused overlay at one composite sample (OverlayPrepared):
// its value, trilinear in its own grid, classified by its own style, and how it combines with
// the anatomy's sample at the same point.
#pragma once

#include <lucent/transfer/lookup_table.h>
#include <lucent/volume/sampling.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "render/isa.h"
#include "render/overlay_layer.h"

namespace lucent::render::LUCENT_ISA {

template <class Real>
struct OverlayHit {
    Real a = 0;
    Vec3<Real> rgb;
};

// The overlay at the anatomy index position p: false where it is transparent (outside its
// voxel box, in a brick without visible values, below the threshold, NaN).
template <class Real>
[[gnu::always_inline]] inline bool overlayAt(const OverlayPrepared& o,
                                             const Vec3<Real>& p,
                                             OverlayHit<Real>& hit) {
    Real q[3];
    for (int a = 0; a < 3; ++a) {
        const double* m = o.overlayFromIndex[a];
        q[a] = Real(m[0]) * p.x + Real(m[1]) * p.y + Real(m[2]) * p.z + Real(m[3]);
        if (!(q[a] >= Real(-0.5) && q[a] <= Real(o.dims[a]) - Real(0.5)))
            return false;
    }
    std::int64_t brick = 0;
    for (int a = 2; a >= 0; --a) {
        const Real c = std::clamp(q[a], Real(0), Real(o.dims[a] - 1));
        const auto b =
            std::min<std::int64_t>(std::int64_t(c) / OverlayPrepared::kBrick, o.nb[a] - 1);
        brick = brick * o.nb[a] + b;
    }
    if (!o.brickVisible[std::size_t(brick)])
        return false;
    const GridSampler<float, Real> sampler(o.values, o.dims);
    const Real v = sampler.trilinear(q[0], q[1], q[2]);
    const Real m = o.twoSided ? std::fabs(v) : v;
    const Real low = Real(o.style.low), high = Real(o.style.high);
    if (!(m > low))
        return false;  // also NaN
    const Real t = std::min(Real(1), (m - low) / (high - low));
    const bool negative = o.twoSided && v < Real(0);
    if constexpr (std::is_same_v<Real, float>) {
        // Float renders: the baked table, linear between entries.
        const float x = t * float(OverlayPrepared::kTable);
        const int i = std::min(int(x), OverlayPrepared::kTable);
        const float f = x - float(i);
        const auto* e = o.table.data() + (negative ? OverlayPrepared::kTable + 2 : 0) + i;
        hit.a = e[0][3] + (e[1][3] - e[0][3]) * f;
        hit.rgb = {e[0][0] + (e[1][0] - e[0][0]) * f, e[0][1] + (e[1][1] - e[0][1]) * f,
                   e[0][2] + (e[1][2] - e[0][2]) * f};
    } else {
        // The reference: the style evaluated exactly.
        const Vec3f c = overlay::colorAt(o.style.colormap, float(negative ? -t : t));
        hit.a = Real(
            transfer::correctOpacity(overlayOpacityAt(o.style, double(t)), o.opacityExponent, 1.0));
        hit.rgb = {Real(transfer::srgbToLinear(c.x)), Real(transfer::srgbToLinear(c.y)),
                   Real(transfer::srgbToLinear(c.z))};
    }
    return hit.a > Real(0);
}

// Two media at one point: their absorptions add, so the opacities combine as
// 1 - (1 - a1)(1 - a2); the emitted colour is the opacity-weighted mean.
template <class Real>
[[gnu::always_inline]] inline void fuseOverlay(const OverlayHit<Real>& o,
                                               Real& a,
                                               Vec3<Real>& rgb) {
    const Real sum = a + o.a;
    rgb = (rgb * a + o.rgb * o.a) * (Real(1) / sum);
    a = Real(1) - (Real(1) - a) * (Real(1) - o.a);
}

// The part [sIn, sOut] of a ray segment (anatomy index space, s in mm from its entry) inside
// the overlay's visible bricks' box; false when it misses it.
inline bool overlaySpan(const OverlayPrepared& o,
                        const Vec3d& entry,
                        const Vec3d& dir,
                        double len,
                        double& sIn,
                        double& sOut) {
    sIn = 0;
    sOut = len;
    for (int a = 0; a < 3; ++a) {
        const double* m = o.overlayFromIndex[a];
        const double q0 = m[0] * entry.x + m[1] * entry.y + m[2] * entry.z + m[3];
        const double dq = m[0] * dir.x + m[1] * dir.y + m[2] * dir.z;
        // A margin of a voxel against the float positions of the samples.
        const double lo = o.visibleLower[a] - 1, hi = o.visibleUpper[a] + 1;
        if (std::abs(dq) < 1e-12) {
            if (q0 < lo || q0 > hi)
                return false;
            continue;
        }
        double ta = (lo - q0) / dq, tb = (hi - q0) / dq;
        if (ta > tb)
            std::swap(ta, tb);
        sIn = std::max(sIn, ta);
        sOut = std::min(sOut, tb);
    }
    return sIn <= sOut;
}

}  // namespace lucent::render::LUCENT_ISA
