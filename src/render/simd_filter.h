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
// its lower corner from voxels, fractions) and the trilinear value.
struct SimdLanes {
    __m256 x, y, z;
    __m256i base;
    const int* voxels;  // SimdFilter::data(), or the chunk's own base (per-chunk addressing)
    __m256 fx, fy, fz;
    __m256 value;
};

template <class T>
class SimdFilter {
public:
    // The voxels are read at data() + base, data() being 2^31 voxels past the first one so
    // that signed 32-bit gather indices reach 2^32 voxels (8 GiB of 16-bit voxels, bricked or
    // not; see BrickedVoxels::fits) at no cost. The gradient reads up to two rows, slices and
    // voxels past a cell. Larger volumes (the volume's own layout) are addressed per chunk:
    // each chunk of 8 samples reads from the slice of its first sample (a 64-bit base), with
    // 32-bit indices relative to it (the chunk spans a few slices; see usable).
    static constexpr std::int64_t kBias = std::int64_t(1) << 31;
    static constexpr std::int64_t kMaxIndex = (std::int64_t(1) << 32) - 1;
    // One base for the whole volume: every index (with the gradient's reach) below 2^32.
    static bool oneBase(const Vec3i& dims) {
        const std::int64_t slice = dims.x * dims.y;
        return slice < (std::int64_t(1) << 29) &&
               dims.x * dims.y * dims.z + 3 * (slice + dims.x) < kMaxIndex;
    }
    // Needs at least 2 voxels per axis, and either one base or, per chunk, indices within
    // +-2^31 of the chunk's first slice: chunkSlices (the most slices 8 consecutive samples
    // of a ray cross, see RayMarch) plus the gradient's reach.
    static bool usable(const Vec3i& dims, double chunkSlices = 8) {
        if (dims.x < 2 || dims.y < 2 || dims.z < 2)
            return false;
        if (oneBase(dims))
            return true;
        const std::int64_t slice = dims.x * dims.y;
        return slice < (std::int64_t(1) << 29) && chunkSlices >= 0 &&
               (chunkSlices + 4) * double(slice) < double(kBias);
    }

    // bricks (may be null): the same voxels in bricks, read instead of data.
    SimdFilter(const T* data,
               const Vec3i& dims,
               const VisibilityFlags& vis,
               const BrickedVoxels* bricks,
               bool perChunk = false)
        : voxels_(reinterpret_cast<const int*>(bricks ? static_cast<const void*>(bricks->data())
                                                      : static_cast<const void*>(data))),
          data_(reinterpret_cast<const int*>(
              reinterpret_cast<std::uintptr_t>(bricks ? static_cast<const void*>(bricks->data())
                                                      : static_cast<const void*>(data)) +
              std::uintptr_t(kBias) * sizeof(T))),
          vis_(vis) {
        maxX_ = _mm256_set1_ps(float(dims.x - 1));
        maxY_ = _mm256_set1_ps(float(dims.y - 1));
        maxZ_ = _mm256_set1_ps(float(dims.z - 1));
        lastX_ = _mm256_set1_epi32(int(dims.x - 2));
        lastY_ = _mm256_set1_epi32(int(dims.y - 2));
        lastZ_ = _mm256_set1_epi32(int(dims.z - 2));
        bricked_ = bricks != nullptr;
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
            // Products past 2^31 wrap: only their value modulo 2^32 matters (kBias).
            auto wrap = [](std::int64_t v) { return int(std::uint32_t(std::uint64_t(v))); };
            constexpr std::int64_t bv = BrickedVoxels::kBrickVoxels;
            brickStep_[1] = _mm256_set1_epi32(wrap(nb.x * bv - c * n));
            brickStep_[2] = _mm256_set1_epi32(wrap(nb.x * nb.y * bv - c * n * n));
            firstStored_ = _mm256_set1_epi32(wrap(1 + n + n * n - kBias));
        } else {
            syi_ = int(dims.x);
            szi_ = int(dims.x * dims.y);
            sy_ = _mm256_set1_epi32(syi_);
            sz_ = _mm256_set1_epi32(szi_);
            // Bricks always have one base (BrickedVoxels::fits); perChunk forces the per-chunk
            // addressing on small volumes (tests).
            perChunk_ = perChunk || !oneBase(dims);
            firstStored_ = _mm256_set1_epi32(perChunk_ ? 0 : int(-kBias));
        }
    }

    // Where the voxels are read: SimdLanes::voxels + base (+ x + y * rowStride + z * sliceStride).
    const T* data() const { return reinterpret_cast<const T*>(data_); }
    bool perChunk() const { return perChunk_; }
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
        } else {
            base = _mm256_add_epi32(base, firstStored_);
        }
        const int* voxels = data_;
        if (perChunk_) {
            // The index wraps modulo 2^32; less the first lane's slice it is the true offset
            // from that slice (usable), where the chunk reads from.
            const std::int64_t first = std::int64_t(_mm256_cvtsi256_si32(k)) * szi_;
            base = _mm256_sub_epi32(base, _mm256_set1_epi32(int(std::uint32_t(first))));
            voxels = reinterpret_cast<const int*>(reinterpret_cast<const T*>(voxels_) + first);
        }
        // The cell's corners c[dx + 2 dy + 4 dz]: one gather per row fetches both x.
        __m256 c[8];
        auto row = [&](int rowOffset, __m256* pair) {
            const __m256i g = _mm256_i32gather_epi32(
                voxels, _mm256_add_epi32(base, _mm256_set1_epi32(rowOffset)), 2);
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
        return {x, y, z, base, voxels, fx, fy, fz, trilinearCorners<Lanes<Float8>>(c, fx, fy, fz)};
    }

private:
    const int* voxels_;  // the first voxel (bricked: the first stored one)
    const int* data_;
    const VisibilityFlags& vis_;
    __m256 maxX_, maxY_, maxZ_;
    __m256i lastX_, lastY_, lastZ_, sy_, sz_;
    int syi_ = 0, szi_ = 0;
    bool bricked_ = false, perChunk_ = false;
    // firstStored_: the bricked layout's first stored voxel less kBias (linear: -kBias; per
    // chunk: 0).
    __m256i brickStep_[3] = {}, firstStored_ = {};
};
#else
// Without AVX2 and FMA the kernels are the scalar ones (RayMarch::kFilter is false).
constexpr bool kHaveSimdFilter = false;
template <class T>
class SimdFilter;
#endif

}  // namespace lucent::render::LUCENT_ISA
