// Private to the render module: the composite kernel, front-to-back emission-absorption with
// early ray termination, over the samples of the bricks that hold visible values; with a
// fused overlay (overlay_sample.h), the overlay's sample is combined with the anatomy's at
// each point of the part of the ray that reaches its visible bricks.
#pragma once

#include <lucent/transfer/lookup_table.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "render/isa.h"
#include "render/overlay_sample.h"
#include "render/ray_march.h"

namespace lucent::render::LUCENT_ISA {

template <class Real, class T, class Cls>
class CompositeRay {
public:
    using March = RayMarch<Real, T, Cls>;
    using V3 = Vec3<Real>;

    CompositeRay(const March& m, const RaySegment<Real>& c)
        : m_(m),
          c_(c),
          opaque_(Real(1) - Real(m.prep.termination)),
          weightScale_(Real(1) / Real(m.prep.fullShadingGradient)),
          needGradient_(m.prep.shading || m.prep.gradientOpacity),
          invCue_(m.prep.depthCueMm > 0 ? Real(1) / Real(m.prep.depthCueMm) : Real(0)) {
        double sIn = 0, sOut = 0;
        if (m.prep.overlay &&
            overlaySpan(*m.prep.overlay, c.walk.o, c.walk.d, double(c.len), sIn, sOut)) {
            overlay_ = m.prep.overlay;
            sIn_ = Real(sIn);
            sOut_ = Real(sOut);
        }
    }

    void run(PixelOut& out, std::int64_t& samples) {
        const std::int64_t count = m_.sampleCount(c_);
        auto range = [this](std::int64_t i0, std::int64_t i1) { return this->range(i0, i1); };
        if (!m_.prep.grid) {
            range(0, count);
        } else {
            // With an overlay, its masks keep the bricks it shows through.
            const auto* ov = m_.prep.overlay;
            const bool own = ov && !ov->brickEmpty.empty();
            const std::uint8_t* empty =
                own ? ov->brickEmpty.data() : m_.prep.tables->brickEmpty.data();
            const std::uint8_t* macroEmpty =
                own ? ov->macroEmpty.data() : m_.prep.tables->macroEmpty.data();
            m_.traverseBricks(
                c_, count, [&](std::int64_t cell) { return macroEmpty[cell] != 0; },
                [&](std::int64_t brick) { return empty[brick] != 0; }, range);
        }
        samples += n_;
        out.r = r_;
        out.g = g_;
        out.b = b_;
        out.a = Real(1) - transmittance_;
    }

private:
    // Front to back: a sample weighs its opacity times the light still passing, kept as
    // transmittance (one FMA per sample on the ray's dependency chain). False once opaque.
    // Depth cueing dims sample i's colour by 1 / (1 + (d / depthCueMm)^2), not its opacity.
    [[gnu::always_inline]] bool blend(std::int64_t i, Real a, Real cr, Real cg, Real cb) {
        Real w = transmittance_ * a;
        if (invCue_ > Real(0)) {
            const Real d = std::max(Real(0), c_.cueStart + m_.sLattice(c_, i)) * invCue_;
            w /= Real(1) + d * d;
        }
        r_ += w * cr;
        g_ += w * cg;
        b_ += w * cb;
        transmittance_ = std::fma(-transmittance_, a, transmittance_);
        return transmittance_ > opaque_;
    }

    // The anatomy's sample at p: false where it is invisible (a, col untouched).
    bool anatomyAt(const V3& p, Real& a, V3& col) const {
        const auto& prep = m_.prep;
        const Real v = m_.value(p);
        std::array<Real, 4> rgba;
        if (!m_.cls.visible(v, rgba))
            return false;
        Real alpha = Real(rgba[3]);
        V3 c{Real(rgba[0]), Real(rgba[1]), Real(rgba[2])};
        if (needGradient_) {
            const V3 gw = m_.gradientWorld(p);
            if (prep.gradientOpacity) {
                const Real f = Real(prep.appearance->gradientOpacity.evaluate(double(length(gw))));
                alpha =
                    Real(transfer::correctOpacity(double(alpha * f), prep.opacityExponent, 1.0));
                if (!(alpha > Real(0)))
                    return false;
            }
            if (prep.shading)
                c = m_.shadeWith(c, gw, c_.light, weightScale_);
        }
        a = alpha;
        col = c;
        return true;
    }

    // The overlay at sample i (s its lattice position), where the ray reaches it.
    [[gnu::always_inline]] bool overlayHit(std::int64_t i, OverlayHit<Real>& hit) const {
        const Real s = m_.sLattice(c_, i);
        return overlay_ && s >= sIn_ && s <= sOut_ && overlayAt(*overlay_, m_.at(c_, s), hit);
    }

    // One sample: classify, gradient opacity and shading, the overlay, blend. False once
    // opaque. (Not forced inline: in the SIMD loop it is the rare path, for lanes the shader
    // declines.)
    bool evaluate(std::int64_t i) {
        const V3 p = m_.at(c_, m_.sLattice(c_, i));
        Real a = 0;
        V3 col{0, 0, 0};
        const bool anatomy = anatomyAt(p, a, col);
        OverlayHit<Real> hit;
        if (overlayHit(i, hit)) {
            fuseOverlay(hit, a, col);
        } else if (!anatomy) {
            return true;
        }
        return blend(i, a, col.x, col.y, col.z);
    }

    // Samples i0 .. i1-1; false once opaque.
    [[gnu::always_inline]] bool range(std::int64_t i0, std::int64_t i1) {
#if LUCENT_ISA_AVX2
        if constexpr (March::kFilter) {
            if (m_.filter)
                return simdRange(i0, i1);
        }
#endif
        for (std::int64_t i = i0; i < i1; ++i) {
            ++n_;
            if (!evaluate(i))
                return false;
        }
        return true;
    }

#if LUCENT_ISA_AVX2
    // 8 samples at a time through the visibility filter; only the lanes it keeps are shaded
    // (by the SIMD shader, or one by one where it declines), in ray order.
    [[gnu::always_inline]] bool simdRange(std::int64_t i0,
                                          std::int64_t i1) requires March::kFilter {
        const auto& filter = *m_.filter;
        const auto& shader = m_.shader;
        const float o[3] = {c_.o.x, c_.o.y, c_.o.z}, d[3] = {c_.d.x, c_.d.y, c_.d.z};
        const float light[3] = {c_.light.x, c_.light.y, c_.light.z};
        // Lanes a chunk ahead: their gathers overlap the shading of the chunk before, and the
        // shader can prefetch what the next chunk's gradient reads.
        SimdLanes next = filter.lanes(i0, o, d, c_.offset, c_.dt);
        for (std::int64_t i = i0; i < i1; i += 8) {
            const SimdLanes lanes = next;
            const bool more = i + 8 < i1;
            if (more)
                next = filter.lanes(i + 8, o, d, c_.offset, c_.dt);
            int mask = filter.mask(lanes);
            const std::int64_t left = i1 - i;
            if (left < 8)
                mask &= (1 << left) - 1;
            n_ += std::min<std::int64_t>(left, 8);
            if (overlay_) {
                // Lanes where the overlay is visible take the fused path (one by one).
                int overlayMask = 0;
                OverlayHit<Real> hits[8];
                for (int k = 0; k < std::min<int>(int(left), 8); ++k) {
                    if (overlayHit(i + k, hits[k]))
                        overlayMask |= 1 << k;
                }
                if (overlayMask) {
                    if (shader && more)
                        shader->prefetch(next);
                    if (!fusedLanes(i, lanes, mask, overlayMask, hits, light))
                        return false;
                    continue;
                }
            }
            if (!mask)
                continue;
            if (shader && more)
                shader->prefetch(next);
            SimdRgba rgba;
            if (shader && shader->shade(lanes, mask, light, weightScale_, rgba)) {
                while (mask) {
                    const int k = __builtin_ctz(unsigned(mask));
                    mask &= mask - 1;
                    if (!blend(i + k, rgba[3][k], rgba[0][k], rgba[1][k], rgba[2][k]))
                        return false;
                }
                continue;
            }
            while (mask) {
                const int k = __builtin_ctz(unsigned(mask));
                mask &= mask - 1;
                if (!evaluate(i + k))
                    return false;
            }
        }
        return true;
    }

    // A chunk where the overlay shows in some lanes: the anatomy's lanes as the SIMD shader
    // (or, where it declines, the scalar path) classifies them, fused with the overlay's.
    bool fusedLanes(std::int64_t i,
                    const SimdLanes& lanes,
                    int mask,
                    int overlayMask,
                    const OverlayHit<Real>* hits,
                    const float* light) requires March::kFilter {
        SimdRgba rgba;
        const bool shaded =
            mask && m_.shader && m_.shader->shade(lanes, mask, light, weightScale_, rgba);
        int all = mask | overlayMask;
        while (all) {
            const int k = __builtin_ctz(unsigned(all));
            all &= all - 1;
            Real a = 0;
            V3 col{0, 0, 0};
            if ((mask >> k) & 1) {
                if (shaded) {
                    a = rgba[3][k];
                    col = {rgba[0][k], rgba[1][k], rgba[2][k]};
                } else {
                    anatomyAt(m_.at(c_, m_.sLattice(c_, i + k)), a, col);
                }
            }
            if ((overlayMask >> k) & 1)
                fuseOverlay(hits[k], a, col);
            if (!blend(i + k, a, col.x, col.y, col.z))
                return false;
        }
        return true;
    }
#endif

    const March& m_;
    const RaySegment<Real>& c_;
    const Real opaque_;  // early ray termination at this transmittance
    const Real weightScale_;
    const bool needGradient_;
    const Real invCue_;  // 1 / depthCueMm, 0 = no depth cueing
    // The overlay, when this ray reaches its visible bricks, over s in [sIn_, sOut_].
    const OverlayPrepared* overlay_ = nullptr;
    Real sIn_ = 0, sOut_ = 0;
    Real r_ = 0, g_ = 0, b_ = 0, transmittance_ = 1;
    std::int64_t n_ = 0;
};

}  // namespace lucent::render::LUCENT_ISA
