// Private to the render module: the isosurface kernel: between consecutive samples, every iso
// value whose side changes is located by bisection, and the surfaces crossed are composited
// front to back (each shaded at its own gradient).
#pragma once

#include <lucent/render/renderer.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "render/isa.h"
#include "render/ray_march.h"

namespace lucent::render::LUCENT_ISA {

template <class Real, class T, class Cls>
class IsosurfaceRay {
public:
    using March = RayMarch<Real, T, Cls>;
    using V3 = Vec3<Real>;

    IsosurfaceRay(const March& m, const RaySegment<Real>& c) : m_(m), c_(c) {}

    // Continues from out (zero for a whole ray; an out-of-core block's seed otherwise).
    void run(PixelOut& out, std::int64_t& samples) {
        r_ = Real(out.r);
        g_ = Real(out.g);
        b_ = Real(out.b);
        alpha_ = Real(out.a);
        const auto& prep = m_.prep;
        // Each iso value is crossed at most once per step, so hits[] never overflows.
        LUCENT_CHECK(prep.isos.size() <= std::size_t(kMaxIsoSurfaces));
        const Real term = Real(prep.termination);
        Real prevS = 0;
        Real prevV = m_.value(c_.o);
        n_ = 1;
        for (std::int64_t i = 0;; ++i) {
            Real s = m_.sLattice(c_, i);
            bool last = false;
            if (!(s < c_.len)) {
                s = c_.len;  // close the last segment at the exit point
                last = true;
            }
            std::int64_t skipTo = -1;
            const Real v = sampleAt(i, s, last, skipTo);
            const int nHits = crossings(prevS, prevV, s, v);
            blendHits(nHits, term);
            if (alpha_ >= term || last)
                break;
            prevV = v;
            prevS = s;
            if (skipTo >= 0) {
                if (skipTo == std::numeric_limits<std::int64_t>::max()) {
                    // The rest of the ray is in empty bricks of the same sides: no crossing
                    // unless the exit sample differs, which the last segment checks.
                    i = std::numeric_limits<std::int64_t>::max() / 4;
                } else {
                    // Continue from the last lattice point inside the brick (same sides).
                    i = skipTo - 1;  // the loop's ++i lands on skipTo
                    prevS = std::min(c_.len, m_.sLattice(c_, skipTo - 1));
                }
            }
        }
        samples += n_;
        out.r = r_;
        out.g = g_;
        out.b = b_;
        out.a = alpha_;
    }

private:
    struct Hit {
        Real s;
        std::size_t iso;
    };

    // The value at s (sample i, or the exit point when last). In a brick with no iso value
    // inside its bounds it is a stand-in with the brick's side of every iso value, and skipTo
    // is the first sample past the brick.
    Real sampleAt(std::int64_t i, Real s, bool last, std::int64_t& skipTo) {
        const auto& prep = m_.prep;
        const V3 p = m_.at(c_, s);
        if (prep.grid && !last) {
            std::int64_t bx, by, bz;
            const std::int64_t brick = m_.brickOf(p, bx, by, bz);
            if (prep.tables->brickEmpty[static_cast<std::size_t>(brick)]) {
                skipTo = m_.nextAfterBrick(c_, i, bx, by, bz);
                return Real(0.5) *
                       (Real(prep.grid->minValue(brick)) + Real(prep.grid->maxValue(brick)));
            }
        }
        ++n_;
        return m_.value(p);
    }

    // The surfaces crossed between prevS and s into hits_, sorted front to back; their count.
    int crossings(Real prevS, Real prevV, Real s, Real v) {
        const auto& isos = m_.prep.isos;
        int nHits = 0;
        for (std::size_t k = 0; k < isos.size(); ++k) {
            const Real iso = Real(isos[k].value);
            if ((prevV < iso) != (v < iso)) {
                Real sHit;
                if (refine(prevS, s, iso, sHit))
                    hits_[nHits++] = {sHit, k};
            }
        }
        for (int h = 1; h < nHits; ++h) {  // insertion sort by depth
            for (int k = h; k > 0 && hits_[k].s < hits_[k - 1].s; --k)
                std::swap(hits_[k], hits_[k - 1]);
        }
        return nHits;
    }

    void blendHits(int nHits, Real term) {
        const auto& prep = m_.prep;
        for (int h = 0; h < nHits && alpha_ < term; ++h) {
            const auto& lin = prep.isoLinear[hits_[h].iso];
            V3 col{Real(lin[0]), Real(lin[1]), Real(lin[2])};
            if (prep.shading) {
                col = m_.shadeWith(col, m_.gradientWorld(m_.at(c_, hits_[h].s)), c_.light,
                                   Real(1e30));
            }
            const Real w = (Real(1) - alpha_) * Real(prep.isos[hits_[h].iso].opacity);
            r_ += w * col.x;
            g_ += w * col.y;
            b_ += w * col.z;
            alpha_ += w;
        }
    }

    // Bisection for f(s) = value(s) - iso on [lo, hi] where the sign changes; sHit = s.
    bool refine(Real lo, Real hi, Real iso, Real& sHit) {
        Real flo = m_.value(m_.at(c_, lo)) - iso, fhi = m_.value(m_.at(c_, hi)) - iso;
        n_ += 2;
        if ((flo < Real(0)) == (fhi < Real(0)))
            return false;
        for (int k = 0; k < m_.prep.bisectIterations; ++k) {
            const Real mid = Real(0.5) * (lo + hi);
            const Real fm = m_.value(m_.at(c_, mid)) - iso;
            ++n_;
            if ((fm < Real(0)) == (flo < Real(0))) {
                lo = mid;
                flo = fm;
            } else {
                hi = mid;
                fhi = fm;
            }
        }
        sHit = flo != fhi ? lo + (hi - lo) * flo / (flo - fhi) : Real(0.5) * (lo + hi);
        return true;
    }

    const March& m_;
    const RaySegment<Real>& c_;
    Hit hits_[kMaxIsoSurfaces];
    Real r_ = 0, g_ = 0, b_ = 0, alpha_ = 0;
    std::int64_t n_ = 0;
};

}  // namespace lucent::render::LUCENT_ISA
