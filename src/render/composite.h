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
        if constexpr (March::kFast) {
            if (!m.prep.tables->preintegration.empty())
                pre_ = &m.prep.tables->preintegration;
        }
        double sIn = 0, sOut = 0;
        if (m.prep.overlay &&
            overlaySpan(*m.prep.overlay, c.walk.o, c.walk.d, double(c.len), sIn, sOut)) {
            overlay_ = m.prep.overlay;
            sIn_ = Real(sIn);
            sOut_ = Real(sOut);
        }
    }

    // Continues from out (zero for a whole ray; an out-of-core block's seed otherwise).
    void run(PixelOut& out, std::int64_t& samples) {
        r_ = Real(out.r);
        g_ = Real(out.g);
        b_ = Real(out.b);
        transmittance_ = Real(1) - Real(out.a);
        const std::int64_t count = m_.sampleCount(c_);
        count_ = count;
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

    // Pre-integration: the value at the front of the segment ending at sample i (the sample
    // before it, or the entry point for the first).
    Real frontOf(std::int64_t i) const {
        if (i == lastIndex_ + 1)
            return lastValue_;
        return m_.value(m_.at(c_, std::max(Real(0), m_.sLattice(c_, i - 1))));
    }

    // Colour and opacity of value v (pre-integration: of the segment from front to v).
    bool classify(Real front, Real v, std::array<Real, 4>& rgba) const {
        if constexpr (March::kFast) {
            if (pre_)
                return pre_->visible(front, v, rgba);
        }
        return m_.cls.visible(v, rgba);
    }

    // The anatomy's sample at p (value v; front: pre-integration's segment front): false where
    // it is invisible (a, col untouched).
    bool anatomyAt(const V3& p, Real v, Real front, Real& a, V3& col) const {
        const auto& prep = m_.prep;
        std::array<Real, 4> rgba;
        if (!classify(front, v, rgba))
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
    // front: the segment's front value (pre-integration), else unused.
    bool evaluate(std::int64_t i, Real front) {
        const V3 p = m_.at(c_, m_.sLattice(c_, i));
        return evaluateAt(i, p, m_.value(p), front);
    }

    // The same at p, value v.
    bool evaluateAt(std::int64_t i, const V3& p, Real v, Real front) {
        Real a = 0;
        V3 col{0, 0, 0};
        const bool anatomy = anatomyAt(p, v, front, a, col);
        OverlayHit<Real> hit;
        if (overlayHit(i, hit)) {
            fuseOverlay(hit, a, col);
        } else if (!anatomy) {
            return true;
        }
        return blend(i, a, col.x, col.y, col.z);
    }

    // Samples i0 .. i1-1; false once opaque. With pre-integration also the segment ending at
    // i1 (its front lies in the range; the walk skips the brick beyond), none twice.
    [[gnu::always_inline]] bool range(std::int64_t i0, std::int64_t i1) {
        if (pre_) {
            i0 = std::max(i0, lastIndex_ + 1);
            i1 = std::min(i1 + 1, count_);
            if (i0 >= i1)
                return true;
        }
#if LUCENT_ISA_AVX2
        if constexpr (March::kFilter) {
            if (m_.filter)
                return simdRange(i0, i1);
        }
#endif
        for (std::int64_t i = i0; i < i1; ++i) {
            ++n_;
            if (!pre_) {
                if (!evaluate(i, 0))
                    return false;
                continue;
            }
            const Real front = frontOf(i);
            const V3 p = m_.at(c_, m_.sLattice(c_, i));
            const Real v = m_.value(p);
            lastIndex_ = i;
            lastValue_ = v;
            if (!evaluateAt(i, p, v, front))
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
            const std::int64_t left = i1 - i;
            const int chunk = int(std::min<std::int64_t>(left, 8));
            // Pre-integration: the segments' fronts, lane k's the value of lane k - 1.
            __m256 front = lanes.value;
            if (pre_) {
                const float first = frontOf(i);
                front = _mm256_permutevar8x32_ps(lanes.value,
                                                 _mm256_setr_epi32(0, 0, 1, 2, 3, 4, 5, 6));
                front = _mm256_blend_ps(front, _mm256_set1_ps(first), 1);
                alignas(32) float values[8];
                _mm256_store_ps(values, lanes.value);
                lastIndex_ = i + chunk - 1;
                lastValue_ = values[chunk - 1];
            }
            alignas(32) float fronts[8];
            _mm256_store_ps(fronts, front);
            int mask = pre_ ? preintegratedMask(*pre_, front, lanes.value) : filter.mask(lanes);
            if (left < 8)
                mask &= (1 << left) - 1;
            n_ += chunk;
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
                    if (!fusedLanes(i, lanes, mask, overlayMask, hits, light, front, fronts))
                        return false;
                    continue;
                }
            }
            if (!mask)
                continue;
            if (shader && more)
                shader->prefetch(next);
            SimdRgba rgba;
            if (shader && shader->shade(lanes, mask, light, weightScale_, rgba, &front)) {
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
                if (!evaluate(i + k, fronts[k]))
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
                    const float* light,
                    const __m256& front,
                    const float* fronts) requires March::kFilter {
        SimdRgba rgba;
        const bool shaded =
            mask && m_.shader && m_.shader->shade(lanes, mask, light, weightScale_, rgba, &front);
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
                    const V3 p = m_.at(c_, m_.sLattice(c_, i + k));
                    anatomyAt(p, m_.value(p), fronts[k], a, col);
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
    // Pre-integration (float renders with the table): the table, the ray's sample count, and
    // the last sample whose value is known (the next segment's front).
    const PreIntegrationTable* pre_ = nullptr;
    std::int64_t count_ = 0;
    std::int64_t lastIndex_ = -2;
    Real lastValue_ = 0;
};

}  // namespace lucent::render::LUCENT_ISA
