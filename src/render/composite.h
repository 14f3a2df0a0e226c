// Private to the render module: the composite kernel, front-to-back emission-absorption with
// early ray termination, over the samples of the bricks that hold visible values.
#pragma once

#include <lucent/transfer/lookup_table.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "render/isa.h"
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
          invCue_(m.prep.depthCueMm > 0 ? Real(1) / Real(m.prep.depthCueMm) : Real(0)) {}

    void run(PixelOut& out, std::int64_t& samples) {
        const std::int64_t count = m_.sampleCount(c_);
        auto range = [this](std::int64_t i0, std::int64_t i1) { return this->range(i0, i1); };
        if (!m_.prep.grid) {
            range(0, count);
        } else {
            const std::uint8_t* empty = m_.prep.tables->brickEmpty.data();
            const std::uint8_t* macroEmpty = m_.prep.tables->macroEmpty.data();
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

    // One sample: classify, gradient opacity and shading, blend. False once opaque. (Not
    // forced inline: in the SIMD loop it is the rare path, for lanes the shader declines.)
    bool evaluate(std::int64_t i) {
        const auto& prep = m_.prep;
        const V3 p = m_.at(c_, m_.sLattice(c_, i));
        const Real v = m_.value(p);
        std::array<Real, 4> rgba;
        if (!m_.cls.visible(v, rgba))
            return true;
        Real a = Real(rgba[3]);
        V3 col{Real(rgba[0]), Real(rgba[1]), Real(rgba[2])};
        if (needGradient_) {
            const V3 gw = m_.gradientWorld(p);
            if (prep.gradientOpacity) {
                const Real f = Real(prep.appearance->gradientOpacity.evaluate(double(length(gw))));
                a = Real(transfer::correctOpacity(double(a * f), prep.opacityExponent, 1.0));
                if (!(a > Real(0)))
                    return true;
            }
            if (prep.shading)
                col = m_.shadeWith(col, gw, c_.light, weightScale_);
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
#endif

    const March& m_;
    const RaySegment<Real>& c_;
    const Real opaque_;  // early ray termination at this transmittance
    const Real weightScale_;
    const bool needGradient_;
    const Real invCue_;  // 1 / depthCueMm, 0 = no depth cueing
    Real r_ = 0, g_ = 0, b_ = 0, transmittance_ = 1;
    std::int64_t n_ = 0;
};

}  // namespace lucent::render::LUCENT_ISA
