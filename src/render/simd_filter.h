// Private to the render module: the SIMD visibility filter of the composite kernel and the
// trilinear values of the projection kernels. For 8 consecutive samples of a ray it computes
// the trilinear value (AVX2 gathers; one 32-bit gather fetches two x-neighbours of 16-bit
// voxels) and whether the lookup table could give any of them a non-zero opacity. The flags
// are dilated by two entries either side, which covers the rounding differences between the
// SIMD and scalar values many times over, so the filter rejects only samples the scalar kernel
// finds invisible too. The values themselves differ from the scalar sampler's by float
// rounding, so images with RenderParams::simd on and off may differ by a level or two.
#pragma once

#include <lucent/core/math.h>

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "render/appearance_tables.h"
#include "render/bricked_voxels.h"
#include "render/isa.h"
#include "render/lanes_avx2.h"

namespace lucent::render::LUCENT_ISA {

template <class T>
constexpr bool kSimdFilterVoxel =
    std::is_same_v<T, std::int16_t> || std::is_same_v<T, std::uint16_t>;

#if LUCENT_ISA_AVX2
constexpr bool kHaveSimdFilter = true;

// Eight consecutive samples of a ray: clamped index positions, the trilinear cell (index of
// its lower corner from origin, fractions) and the trilinear value. origin is the filter's
// voxels for layouts of fewer than 2^31 voxels, else a point near lane 0's cell, so that base
// stays a 32-bit offset; null when the lanes lie too far apart for that (base is then unset
// and only the values are valid).
struct SimdLanes {
    __m256 x, y, z;
    __m256i base;
    const int* origin;
    __m256 fx, fy, fz;
    __m256 value;
};

template <class T>
class SimdFilter {
public:
    // Needs at least 2 voxels per axis (any count: layouts of 2^31 voxels or more are read
    // from a 64-bit origin per 8 lanes, see SimdLanes).
    static bool usable(const Vec3i& dims) { return dims.x >= 2 && dims.y >= 2 && dims.z >= 2; }

    // bricks (may be null): the same voxels in bricks, read instead of data. wideFrom: the
    // layout size (voxels) from which offsets are taken from a per-lanes origin, and their
    // bound (a smaller one lets tests take that path on small volumes).
    SimdFilter(const T* data,
               const Vec3i& dims,
               const VisibilityFlags& vis,
               const BrickedVoxels* bricks,
               std::int64_t wideFrom = (std::int64_t(1) << 31) - 1)
        : data_(reinterpret_cast<const int*>(bricks ? static_cast<const void*>(bricks->data())
                                                    : data)),
          vis_(vis) {
        maxX_ = _mm256_set1_ps(float(dims.x - 1));
        maxY_ = _mm256_set1_ps(float(dims.y - 1));
        maxZ_ = _mm256_set1_ps(float(dims.z - 1));
        lastX_ = _mm256_set1_epi32(int(dims.x - 2));
        lastY_ = _mm256_set1_epi32(int(dims.y - 2));
        lastZ_ = _mm256_set1_epi32(int(dims.z - 2));
        bricked_ = bricks != nullptr;
        // The 32-bit strides below wrap modulo 2^32 for large layouts; offsets between lanes
        // stay exact while they are below 2^31 in magnitude (maxSpread_).
        auto wrap = [](std::int64_t v) { return int(std::uint32_t(std::uint64_t(v))); };
        const std::int64_t limit = wideFrom;
        if (bricked_) {
            // base = brick * kBrickVoxels + local, written per axis as index * row stride plus
            // brick * (brick stride - kCells * row stride).
            constexpr int n = BrickedVoxels::kStored, c = BrickedVoxels::kCells;
            const Vec3i nb = bricks->brickDims();
            syi_ = n;
            szi_ = n * n;
            sy_ = _mm256_set1_epi32(syi_);
            sz_ = _mm256_set1_epi32(szi_);
            brickStep_[0] = _mm256_set1_epi32(BrickedVoxels::kBrickVoxels - c);
            constexpr std::int64_t bv = BrickedVoxels::kBrickVoxels;
            brickStep_[1] = _mm256_set1_epi32(wrap(nb.x * bv - c * n));
            brickStep_[2] = _mm256_set1_epi32(wrap(nb.x * nb.y * bv - c * n * n));
            firstStored_ = _mm256_set1_epi32(1 + n + n * n);
            nbx_ = nb.x;
            nbxy_ = nb.x * nb.y;
            wide_ = nb.x * nb.y * nb.z * bv >= limit;
            // Lanes whose cells differ by at most s per axis differ by at most s / kCells + 1
            // bricks per axis, and by less than one brick inside it.
            const std::int64_t perBrick = (1 + nb.x + nb.x * nb.y) * bv;
            maxSpread_ = float(c * ((limit - bv) / perBrick - 1));
        } else {
            syi_ = wrap(dims.x);
            szi_ = wrap(dims.x * dims.y);
            sy_ = _mm256_set1_epi32(syi_);
            sz_ = _mm256_set1_epi32(szi_);
            sy64_ = dims.x;
            sz64_ = dims.x * dims.y;
            wide_ = dims.x * dims.y * dims.z >= limit;
            // The gradient also reads up to two rows, slices and voxels either side of the cell.
            maxSpread_ = float(limit / (1 + sy64_ + sz64_) - 3);
        }
    }

    // Where the voxels are read: base (SimdLanes) + x + y * rowStride + z * sliceStride.
    const T* data() const { return reinterpret_cast<const T*>(data_); }
    int rowStride() const { return syi_; }
    int sliceStride() const { return szi_; }

    // Bit k set: sample i0 + k may be visible. o, d: ray entry and direction per mm (index
    // space); samples at (i + offset) * dt.
    int mask(std::int64_t i0, const float o[3], const float d[3], float offset, float dt) const {
        return mask(lanes(i0, o, d, offset, dt));
    }
    int mask(const SimdLanes& l) const {
        const __m256 zero = _mm256_setzero_ps();
        const __m256 v = l.value;
        __m256 t = _mm256_mul_ps(_mm256_sub_ps(v, _mm256_set1_ps(vis_.lower)),
                                 _mm256_set1_ps(vis_.invBin));
        t = _mm256_min_ps(_mm256_max_ps(t, zero), _mm256_set1_ps(vis_.last));
        if (vis_.intervalCount > 0) {
            // Integer table positions (as the scalar lookup truncates) inside a flagged run.
            const __m256 ti = _mm256_round_ps(t, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
            __m256 in = _mm256_setzero_ps();
            for (int r = 0; r < vis_.intervalCount; ++r) {
                in = _mm256_or_ps(
                    in, _mm256_and_ps(
                            _mm256_cmp_ps(ti, _mm256_set1_ps(vis_.intervalLo[r]), _CMP_GE_OQ),
                            _mm256_cmp_ps(ti, _mm256_set1_ps(vis_.intervalHi[r]), _CMP_LT_OQ)));
            }
            return _mm256_movemask_ps(in);
        }
        const __m256i flag = _mm256_i32gather_epi32(vis_.flags.data(), _mm256_cvttps_epi32(t), 4);
        return _mm256_movemask_ps(
            _mm256_castsi256_ps(_mm256_cmpgt_epi32(flag, _mm256_setzero_si256())));
    }

    // Samples i0 .. i0 + 7 and their trilinear values (the scalar sampler's clamping; equal to
    // it up to float rounding).
    SimdLanes lanes(
        std::int64_t i0, const float o[3], const float d[3], float offset, float dt) const {
        const __m256 lane = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
        const __m256 s = _mm256_mul_ps(
            _mm256_add_ps(_mm256_add_ps(_mm256_set1_ps(float(i0)), lane), _mm256_set1_ps(offset)),
            _mm256_set1_ps(dt));
        __m256 x = _mm256_fmadd_ps(_mm256_set1_ps(d[0]), s, _mm256_set1_ps(o[0]));
        __m256 y = _mm256_fmadd_ps(_mm256_set1_ps(d[1]), s, _mm256_set1_ps(o[1]));
        __m256 z = _mm256_fmadd_ps(_mm256_set1_ps(d[2]), s, _mm256_set1_ps(o[2]));
        const __m256 zero = _mm256_setzero_ps();
        x = _mm256_min_ps(_mm256_max_ps(x, zero), maxX_);
        y = _mm256_min_ps(_mm256_max_ps(y, zero), maxY_);
        z = _mm256_min_ps(_mm256_max_ps(z, zero), maxZ_);
        // The cell's lower corner, kept one below the last voxel (the upper corner then exists;
        // on the last voxel the fraction becomes 1 and gives the same value).
        const __m256i i = _mm256_min_epi32(_mm256_cvttps_epi32(x), lastX_);
        const __m256i j = _mm256_min_epi32(_mm256_cvttps_epi32(y), lastY_);
        const __m256i k = _mm256_min_epi32(_mm256_cvttps_epi32(z), lastZ_);
        const __m256 fx = _mm256_sub_ps(x, _mm256_cvtepi32_ps(i));
        const __m256 fy = _mm256_sub_ps(y, _mm256_cvtepi32_ps(j));
        const __m256 fz = _mm256_sub_ps(z, _mm256_cvtepi32_ps(k));
        __m256i base = _mm256_add_epi32(
            i, _mm256_add_epi32(_mm256_mullo_epi32(j, sy_), _mm256_mullo_epi32(k, sz_)));
        if (bricked_) {
            constexpr int shift = BrickedVoxels::kShift;
            const __m256i bricks = _mm256_add_epi32(
                _mm256_mullo_epi32(_mm256_srli_epi32(i, shift), brickStep_[0]),
                _mm256_add_epi32(_mm256_mullo_epi32(_mm256_srli_epi32(j, shift), brickStep_[1]),
                                 _mm256_mullo_epi32(_mm256_srli_epi32(k, shift), brickStep_[2])));
            base = _mm256_add_epi32(base, _mm256_add_epi32(bricks, firstStored_));
        }
        __m256 c[8];
        const int* origin = data_;
        if (wide_) {
            // Up to 8 samples apart (plus a cell): far lanes are read one by one.
            const float spread =
                7 * dt * std::max({std::abs(d[0]), std::abs(d[1]), std::abs(d[2])}) + 1;
            if (!(spread <= maxSpread_)) {
                farCorners(i, j, k, c);
                return {x,
                        y,
                        z,
                        _mm256_setzero_si256(),
                        nullptr,
                        fx,
                        fy,
                        fz,
                        trilinearCorners<Lanes<Float8>>(c, fx, fy, fz)};
            }
            // base becomes the offset from lane 0's cell, exact modulo 2^32.
            const std::int64_t first =
                index64(_mm256_cvtsi256_si32(i), _mm256_cvtsi256_si32(j), _mm256_cvtsi256_si32(k));
            origin = reinterpret_cast<const int*>(reinterpret_cast<const T*>(data_) + first);
            base =
                _mm256_sub_epi32(base, _mm256_permutevar8x32_epi32(base, _mm256_setzero_si256()));
        }
        // The cell's corners c[dx + 2 dy + 4 dz]: one gather per row fetches both x.
        auto row = [&](int rowOffset, __m256* pair) {
            const __m256i g = _mm256_i32gather_epi32(
                origin, _mm256_add_epi32(base, _mm256_set1_epi32(rowOffset)), 2);
            __m256i lo, hi;
            if constexpr (std::is_same_v<T, std::int16_t>) {
                lo = _mm256_srai_epi32(_mm256_slli_epi32(g, 16), 16);
                hi = _mm256_srai_epi32(g, 16);
            } else {
                lo = _mm256_and_si256(g, _mm256_set1_epi32(0xFFFF));
                hi = _mm256_srli_epi32(g, 16);
            }
            pair[0] = _mm256_cvtepi32_ps(lo);
            pair[1] = _mm256_cvtepi32_ps(hi);
        };
        row(0, c);
        row(syi_, c + 2);
        row(szi_, c + 4);
        row(syi_ + szi_, c + 6);
        return {x, y, z, base, origin, fx, fy, fz, trilinearCorners<Lanes<Float8>>(c, fx, fy, fz)};
    }

private:
    // The 64-bit index of cell (i, j, k)'s lower corner in the layout read.
    std::int64_t index64(std::int64_t i, std::int64_t j, std::int64_t k) const {
        if (!bricked_)
            return i + j * sy64_ + k * sz64_;
        constexpr int shift = BrickedVoxels::kShift, mask = BrickedVoxels::kCells - 1;
        const std::int64_t brick = (i >> shift) + (j >> shift) * nbx_ + (k >> shift) * nbxy_;
        return brick * BrickedVoxels::kBrickVoxels + (i & mask) + 1 +
               ((j & mask) + 1) * std::int64_t(syi_) + ((k & mask) + 1) * std::int64_t(szi_);
    }

    // The corners the row gathers fetch, lane by lane with 64-bit indices.
    void farCorners(__m256i i, __m256i j, __m256i k, __m256 c[8]) const {
        alignas(32) int ii[8], jj[8], kk[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(ii), i);
        _mm256_store_si256(reinterpret_cast<__m256i*>(jj), j);
        _mm256_store_si256(reinterpret_cast<__m256i*>(kk), k);
        const std::int64_t sy = bricked_ ? syi_ : sy64_, sz = bricked_ ? szi_ : sz64_;
        const std::int64_t rows[4] = {0, sy, sz, sy + sz};
        const T* voxels = reinterpret_cast<const T*>(data_);
        alignas(32) float v[8][8];
        for (int lane = 0; lane < 8; ++lane) {
            const std::int64_t at = index64(ii[lane], jj[lane], kk[lane]);
            for (int r = 0; r < 4; ++r) {
                v[2 * r][lane] = float(voxels[at + rows[r]]);
                v[2 * r + 1][lane] = float(voxels[at + rows[r] + 1]);
            }
        }
        for (int n = 0; n < 8; ++n) c[n] = _mm256_load_ps(v[n]);
    }

    const int* data_;
    const VisibilityFlags& vis_;
    __m256 maxX_, maxY_, maxZ_;
    __m256i lastX_, lastY_, lastZ_, sy_, sz_;
    int syi_ = 0, szi_ = 0;
    bool bricked_ = false;
    __m256i brickStep_[3] = {}, firstStored_ = {};
    // Layouts of 2^31 voxels or more (SimdLanes::origin).
    bool wide_ = false;
    float maxSpread_ = 0;
    std::int64_t sy64_ = 0, sz64_ = 0, nbx_ = 0, nbxy_ = 0;
};
#else
// Without AVX2 and FMA the kernels are the scalar ones (RayMarch::kFilter is false).
constexpr bool kHaveSimdFilter = false;
template <class T>
class SimdFilter;
#endif

}  // namespace lucent::render::LUCENT_ISA
