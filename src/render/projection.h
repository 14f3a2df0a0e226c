// Private to the render module: the projection kernels: maximum (MIP) and minimum (MinIP)
// intensity, which skip bricks that cannot beat the running extreme, and the average.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "render/isa.h"
#include "render/ray_march.h"

namespace lucent::render::LUCENT_ISA {

template <class Real, class T, class Cls>
class ProjectionRay {
public:
    using March = RayMarch<Real, T, Cls>;

    ProjectionRay(const March& m, const RaySegment<Real>& c)
        : m_(m),
          c_(c),
          isMax_(m.prep.mode == RenderMode::Mip),
          isMin_(m.prep.mode == RenderMode::MinIp),
          best_(isMax_ ? -std::numeric_limits<Real>::infinity()
                       : std::numeric_limits<Real>::infinity()),
          sampledBeyond_(-best_) {}

    // extremeHint (may be null): in, the neighbouring pixel's extreme as a guess; out, this
    // pixel's.
    void run(PixelOut& out, std::int64_t& samples, float* extremeHint) {
        const auto& prep = m_.prep;
        auto range = [this](std::int64_t i0, std::int64_t i1) { return this->range(i0, i1); };
        const std::int64_t count = m_.sampleCount(c_);
        if (!prep.grid || !(isMax_ || isMin_)) {
            range(0, count);
        } else if (extremeHint && std::isfinite(*extremeHint) &&
                   aboveGuess(count, Real(*extremeHint) - Real(prep.guessMargin) * sign(), range)) {
            // Exact: the guess pass found a value beyond the guess.
        } else if (!extremeFirst(count, range)) {
            // (A failed guess pass sampled every brick beyond the guess: not again.)
            auto beatsMacro = [&](std::int64_t cell) {
                const auto i = std::size_t(cell);
                return n_ == 0 || (isMax_ && Real(prep.tables->macroMax[i]) > best_) ||
                       (isMin_ && Real(prep.tables->macroMin[i]) < best_);
            };
            // A brick that cannot beat the running extreme is skipped (after the first sample).
            auto beats = [&](std::int64_t brick) {
                const Real key =
                    Real(isMax_ ? prep.grid->maxValue(brick) : prep.grid->minValue(brick));
                return !sampled(key) && (n_ == 0 || (isMax_ ? key > best_ : key < best_));
            };
            m_.traverseBricks(
                c_, count, [&](std::int64_t cell) { return !beatsMacro(cell); },
                [&](std::int64_t brick) { return !beats(brick); }, range);
        }
        if (n_ == 0) {
            // A chord shorter than the step: one sample at its middle.
            const Real v = m_.value(m_.at(c_, c_.len * Real(0.5)));
            n_ = 1;
            best_ = v;
            sum_ = v;
        }
        samples += n_;
        out.value = double((isMax_ || isMin_) ? best_ : sum_ / Real(n_));
        if (extremeHint)
            *extremeHint = float(best_);
    }

private:
    Real sign() const { return isMax_ ? Real(1) : Real(-1); }

    // Whether a brick of this bound was sampled whole by a failed guess pass.
    bool sampled(Real key) const { return isMax_ ? key > sampledBeyond_ : key < sampledBeyond_; }

    [[gnu::always_inline]] bool range(std::int64_t i0, std::int64_t i1) {
#if LUCENT_ISA_AVX2
        if constexpr (March::kFilter) {
            if (m_.filter && (isMax_ || isMin_)) {
                simdRange(i0, i1);
                return true;
            }
        }
#endif
        for (std::int64_t i = i0; i < i1; ++i) {
            const Real v = m_.value(m_.at(c_, m_.sLattice(c_, i)));
            ++n_;
            if (isMax_)
                best_ = std::max(best_, v);
            if (isMin_)
                best_ = std::min(best_, v);
            sum_ += v;
        }
        return true;
    }

#if LUCENT_ISA_AVX2
    // The extreme 8 values at a time (AVX2); the same per sample whatever the range.
    [[gnu::always_inline]] void simdRange(std::int64_t i0,
                                          std::int64_t i1) requires March::kFilter {
        const float o[3] = {c_.o.x, c_.o.y, c_.o.z}, d[3] = {c_.d.x, c_.d.y, c_.d.z};
        // Lanes past the range's end hold the neutral value.
        const __m256 neutral = _mm256_set1_ps(isMax_ ? -std::numeric_limits<float>::infinity()
                                                     : std::numeric_limits<float>::infinity());
        const __m256 lane = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
        __m256 extreme = _mm256_set1_ps(best_);
        for (std::int64_t i = i0; i < i1; i += 8) {
            __m256 v = m_.filter->lanes(i, o, d, c_.offset, c_.dt).value;
            const std::int64_t left = i1 - i;
            if (left < 8) {
                v = _mm256_blendv_ps(neutral, v,
                                     _mm256_cmp_ps(lane, _mm256_set1_ps(float(left)), _CMP_LT_OQ));
            }
            // NaN keeps the extreme.
            extreme = isMax_ ? _mm256_max_ps(v, extreme) : _mm256_min_ps(v, extreme);
            n_ += std::min<std::int64_t>(left, 8);
        }
        alignas(32) float e[8];
        _mm256_store_ps(e, extreme);
        for (float x : e) best_ = isMax_ ? std::max(best_, x) : std::min(best_, x);
    }
#endif

    // The most promising brick first: one walk records the bricks along the ray with their
    // bounds (maximum for MIP, minimum for MinIP); the most extreme brick is sampled first,
    // then the others in ray order unless their bound cannot beat the running extreme, each
    // brick's widened sample range whole (neighbours may share border samples: harmless for an
    // extreme). The result is the extreme of sampling everything. Returns false (nothing done)
    // when the ray crosses too many bricks for the buffer.
    template <class Range>
    bool extremeFirst(std::int64_t count, Range&& range) {
        constexpr int kMaxBricks = 512;
        float key[kMaxBricks];
        double tIn[kMaxBricks], tOut[kMaxBricks];
        int nb = 0;
        const float* bounds = isMax_ ? m_.prep.grid->maxData() : m_.prep.grid->minData();
        CellWalk walk = m_.bricksAlong(c_);
        WalkSegment s;
        while (walk.next(s)) {
            if (nb == kMaxBricks)
                return false;
            key[nb] = bounds[s.cell];
            tIn[nb] = s.tIn;
            tOut[nb] = s.tOut;
            ++nb;
        }
        auto sampleBrick = [&](int k) {
            const auto [i0, i1] = m_.samplesOf(c_, tIn[k], tOut[k], count);
            if (i1 > i0)
                range(i0, i1);
        };
        int first = 0;
        for (int k = 1; k < nb; ++k) {
            if (isMax_ ? key[k] > key[first] : key[k] < key[first])
                first = k;
        }
        if (!sampled(Real(key[first])))
            sampleBrick(first);
        for (int k = 0; k < nb; ++k) {
            if (k == first || sampled(Real(key[k])))
                continue;
            if (n_ > 0 && (isMax_ ? !(Real(key[k]) > best_) : !(Real(key[k]) < best_)))
                continue;
            sampleBrick(k);
        }
        return true;
    }

    // From a guess g of the extreme (the neighbouring pixel's, less a margin): only coarse
    // cells and bricks whose bound beats max(g, running extreme) are walked and sampled. When
    // the extreme found beats g it is exact (every brick left out is bounded by g or by the
    // extreme found); otherwise returns false, and the samples taken so far stay valid for the
    // full search. The running extreme then never passed g, so every brick bounded beyond g
    // (in a coarse cell bounded beyond g, as every such brick's cell is) was sampled whole: the
    // full search leaves those out.
    template <class Range>
    bool aboveGuess(std::int64_t count, Real guess, Range&& range) {
        auto beats = [&](float key) {
            const Real bar =
                n_ == 0 ? guess : (isMax_ ? std::max(guess, best_) : std::min(guess, best_));
            return isMax_ ? Real(key) > bar : Real(key) < bar;
        };
        const auto& prep = m_.prep;
        const float* brickBounds = isMax_ ? prep.grid->maxData() : prep.grid->minData();
        const float* macroBounds =
            isMax_ ? prep.tables->macroMax.data() : prep.tables->macroMin.data();
        m_.traverseBricks(
            c_, count, [&](std::int64_t cell) { return !beats(macroBounds[cell]); },
            [&](std::int64_t b) { return !beats(brickBounds[b]); }, range);
        if (n_ > 0 && (isMax_ ? best_ >= guess : best_ <= guess))
            return true;
        sampledBeyond_ = guess;
        return false;
    }

    const March& m_;
    const RaySegment<Real>& c_;
    const bool isMax_, isMin_;
    Real best_;
    // Bricks bounded beyond this were sampled by a failed guess pass (none: +-infinity).
    Real sampledBeyond_;
    Real sum_ = 0;
    std::int64_t n_ = 0;
};

}  // namespace lucent::render::LUCENT_ISA
