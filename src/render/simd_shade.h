// Private to the render module: the visible samples of the composite kernel, eight at a time.
// For the lanes the visibility filter keeps it classifies the filter's trilinear values with
// the baked table, takes the index-space gradient (central differences at the cell's eight
// corners, trilinearly weighted: the scalar gradientIndexShared) and shades; the table lookup,
// the gradient's weighting and Blinn-Phong are the templates over Lanes the scalar kernel runs
// too. Sixteen gathers fetch the 56 voxels: one 64-bit gather per lane brings four
// x-neighbours of a core row, one 32-bit gather two of a side row. Results equal the scalar
// kernel's up to float rounding (the scalar kernel stays the oracle).
#pragma once

#include "render/isa.h"
#include "render/simd_filter.h"

namespace lucent::render::LUCENT_ISA {

// What the shader needs per frame: the classifier's tables and the lighting.
struct SimdShading {
    const float* alpha = nullptr;  // opacity per table entry (+1 guard entry)
    const float* rgb = nullptr;    // linear RGB per entry, stride 4 (+1 guard entry)
    float lower = 0, invBin = 1, last = 0;
    float gradientWorldFromIndex[3][3] = {};
    bool shading = true;
    PhongTerms phong;
    const float* specularTable = nullptr;  // ndl^power at i / specularTableSize, + 1 entry
    int specularTableSize = 1;
    // Pre-integrated classification (null: the 1D table above classifies).
    const PreIntegrationTable* preintegration = nullptr;
};

#if LUCENT_ISA_AVX2

// rgba[c][lane]: linear colour after shading (c = 0..2) and the table opacity (c = 3).
using SimdRgba = float[4][8];

// A 3-vector per lane (Vec3<__m256> would drop the vector type's alignment attributes).
struct Lanes3 {
    __m256 x, y, z;
};

// Bit k set: the segment from front[k] to back[k] may be visible in the pre-integrated table
// (its grid positions meet one flagged within a grid step, PreIntegrationTable::visibleBefore).
inline int preintegratedMask(const PreIntegrationTable& t, __m256 front, __m256 back) {
    using L = Lanes<Float8>;
    auto position = [&](__m256 v) {
        return L::min(L::max(L::mul(L::sub(v, L::set(t.lower)), L::set(t.invBin)), L::set(0)),
                      L::set(t.last));
    };
    const __m256 a = position(front), b = position(back);
    const __m256i lo = L::truncate(L::min(a, b)), hi = L::truncate(L::max(a, b));
    const __m256i before = _mm256_i32gather_epi32(t.visibleBefore.data(), lo, 4);
    const __m256i upTo = _mm256_i32gather_epi32(t.visibleBefore.data(), L::addInt(hi, 2), 4);
    return _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(upTo, before)));
}

template <class T>
class SimdShader {
public:
    // Reads the voxels where the filter does (its layout, and each chunk's base and indices).
    SimdShader(const SimdFilter<T>& filter, const Vec3i& dims, const SimdShading& s) : s_(s) {
        sy_ = filter.rowStride();
        sz_ = filter.sliceStride();
        // gradientIndexShared's interior: one voxel from every face.
        limit_[0] = _mm256_set1_ps(float(dims.x - 2));
        limit_[1] = _mm256_set1_ps(float(dims.y - 2));
        limit_[2] = _mm256_set1_ps(float(dims.z - 2));
    }

    // Fills rgba for the lanes of l; false (nothing done) when a lane of `mask` lies within a
    // voxel of the border, where the scalar kernel's clamped gradient applies.
    // With pre-integration, front holds the values at the samples before l's (the segments'
    // fronts; the gradient, and so the shading, is the back sample's).
    bool shade(const SimdLanes& l,
               int mask,
               const float light[3],
               float weightScale,
               SimdRgba& rgba,
               const __m256* front = nullptr) const {
        const __m256 one = _mm256_set1_ps(1.0f);
        __m256 inside = _mm256_and_ps(_mm256_cmp_ps(l.x, one, _CMP_GE_OQ),
                                      _mm256_cmp_ps(l.x, limit_[0], _CMP_LT_OQ));
        inside = _mm256_and_ps(inside, _mm256_and_ps(_mm256_cmp_ps(l.y, one, _CMP_GE_OQ),
                                                     _mm256_cmp_ps(l.y, limit_[1], _CMP_LT_OQ)));
        inside = _mm256_and_ps(inside, _mm256_and_ps(_mm256_cmp_ps(l.z, one, _CMP_GE_OQ),
                                                     _mm256_cmp_ps(l.z, limit_[2], _CMP_LT_OQ)));
        if ((_mm256_movemask_ps(inside) & mask) != mask)
            return false;
        // Lanes not in the mask read the first masked lane's voxels: no reads outside the
        // volume and no cache lines fetched for samples nobody needs.
        const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
        const __m256i wanted =
            _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(mask), bit), bit);
        SimdLanes safe = l;
        safe.base = _mm256_blendv_epi8(
            _mm256_permutevar8x32_epi32(l.base, _mm256_set1_epi32(__builtin_ctz(unsigned(mask)))),
            l.base, wanted);

        // Classification: the LutClassifier's linear interpolation between entries.
        using L = Lanes<Float8>;
        __m256 alpha, rgb[3];
        if (s_.preintegration && front) {
            preintegrated(*front, l.value, alpha, rgb);
        } else {
            __m256i ti;
            __m256 f;
            tablePosition<L>(l.value, s_.lower, s_.invBin, s_.last, ti, f);
            alpha = tableLerp<L>(s_.alpha, ti, 1, f);
            const __m256i ti4 = _mm256_slli_epi32(ti, 2);
            rgb[0] = tableLerp<L>(s_.rgb, ti4, 4, f);
            rgb[1] = tableLerp<L>(s_.rgb, L::addInt(ti4, 1), 4, f);
            rgb[2] = tableLerp<L>(s_.rgb, L::addInt(ti4, 2), 4, f);
        }
        _mm256_storeu_ps(rgba[3], alpha);
        if (s_.shading) {
            Lanes3 gi;
            gradientIndex(safe, gi);
            const __m256 in[3] = {gi.x, gi.y, gi.z};
            __m256 gw[3];
            transformLanes<L>(s_.gradientWorldFromIndex, in, gw);
            blinnPhong<L>(
                gw, light, weightScale, s_.phong,
                [&](__m256 ndl) {
                    return specularFromTable<L>(s_.specularTable, s_.specularTableSize, ndl);
                },
                rgb);
        }
        for (int c = 0; c < 3; ++c) _mm256_storeu_ps(rgba[c], rgb[c]);
        return true;
    }

    // Asks for the voxel rows the gradient of l's samples reads in the slices beside their
    // cells (k - 1 and k + 2; the filter has loaded the cells' own), at lanes 0, 3 and 7 (the
    // chunk's ends and middle), from x = i - 1 as the quad rows read.
    void prefetch(const SimdLanes& l) const {
        alignas(32) int base[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(base), l.base);
        // Addresses as integers: next to the volume's faces they may lie outside the voxels (a
        // prefetch never faults).
        const auto voxels = reinterpret_cast<std::uintptr_t>(l.voxels);
        for (int lane : {0, 3, 7}) {
            for (int offset : {-sz_, sy_ - sz_, 2 * sz_, sy_ + 2 * sz_}) {
                const std::intptr_t at = 2 * (std::intptr_t(base[lane]) - 1 + offset);
                _mm_prefetch(reinterpret_cast<const char*>(voxels + std::uintptr_t(at)),
                             _MM_HINT_T0);
            }
        }
    }

    // Central differences at the eight corners, weighted as the trilinear value (times 2): the
    // scalar gradientIndexShared (public for the conformance tests).
    void gradientIndex(const SimdLanes& l, Lanes3& gi) const {
        const int sy = sy_, sz = sz_;
        __m256 core[2][2][4];  // [dz][dy][x - i + 1]
        for (int dz = 0; dz < 2; ++dz) {
            for (int dy = 0; dy < 2; ++dy) quadRow(l, dy * sy + dz * sz, core[dz][dy]);
        }
        // The differences at the corners c = dx + 2 dy + 4 dz (x = i + dx, ...), g[axis][c].
        __m256 g[3][8];
        for (int dz = 0; dz < 2; ++dz) {
            for (int dy = 0; dy < 2; ++dy) {
                const __m256* e = core[dz][dy];
                g[0][2 * dy + 4 * dz] = _mm256_sub_ps(e[2], e[0]);
                g[0][1 + 2 * dy + 4 * dz] = _mm256_sub_ps(e[3], e[1]);
            }
        }
        for (int dz = 0; dz < 2; ++dz) {
            // y differences: rows j+1 - j-1 (dy = 0) and j+2 - j (dy = 1).
            __m256 m0, m1, p0, p1;
            pairRow(l, -sy + dz * sz, m0, m1);
            pairRow(l, 2 * sy + dz * sz, p0, p1);
            g[1][4 * dz] = _mm256_sub_ps(core[dz][1][1], m0);
            g[1][1 + 4 * dz] = _mm256_sub_ps(core[dz][1][2], m1);
            g[1][2 + 4 * dz] = _mm256_sub_ps(p0, core[dz][0][1]);
            g[1][3 + 4 * dz] = _mm256_sub_ps(p1, core[dz][0][2]);
        }
        for (int dy = 0; dy < 2; ++dy) {
            // z differences: slices k+1 - k-1 (dz = 0) and k+2 - k (dz = 1).
            __m256 m0, m1, p0, p1;
            pairRow(l, dy * sy - sz, m0, m1);
            pairRow(l, dy * sy + 2 * sz, p0, p1);
            g[2][2 * dy] = _mm256_sub_ps(core[1][dy][1], m0);
            g[2][1 + 2 * dy] = _mm256_sub_ps(core[1][dy][2], m1);
            g[2][2 * dy + 4] = _mm256_sub_ps(p0, core[0][dy][1]);
            g[2][2 * dy + 5] = _mm256_sub_ps(p1, core[0][dy][2]);
        }
        __m256 out[3];
        gradientFromCornerDifferences<Lanes<Float8>>(g, l.fx, l.fy, l.fz, out);
        gi = {out[0], out[1], out[2]};
    }

private:
    // The pre-integrated table's bilinear interpolation (PreIntegrationTable::visible).
    void preintegrated(__m256 front, __m256 back, __m256& alpha, __m256 rgb[3]) const {
        using L = Lanes<Float8>;
        const PreIntegrationTable& t = *s_.preintegration;
        __m256i i, j;
        __m256 fi, fj;
        tablePosition<L>(front, t.lower, t.invBin, t.last, i, fi);
        tablePosition<L>(back, t.lower, t.invBin, t.last, j, fj);
        const __m256i e = _mm256_add_epi32(_mm256_mullo_epi32(i, _mm256_set1_epi32(t.stride)), j);
        auto bilinear = [&](const float* table, __m256i at, int n) {
            const __m256 a = tableLerp<L>(table, at, n, fj);
            const __m256 b = tableLerp<L>(table, L::addInt(at, n * t.stride), n, fj);
            return lerpLanes<L>(a, b, fi);
        };
        alpha = bilinear(t.alpha.data(), e, 1);
        const __m256i e4 = _mm256_slli_epi32(e, 2);
        for (int c = 0; c < 3; ++c) rgb[c] = bilinear(t.rgb.data(), L::addInt(e4, c), 4);
    }

    static __m256 toFloat(__m256i v) { return _mm256_cvtepi32_ps(v); }
    // The low and high 16-bit halves of 32-bit lanes, widened.
    static __m256 low16(__m256i v) {
        if constexpr (std::is_same_v<T, std::int16_t>)
            return toFloat(_mm256_srai_epi32(_mm256_slli_epi32(v, 16), 16));
        return toFloat(_mm256_and_si256(v, _mm256_set1_epi32(0xFFFF)));
    }
    static __m256 high16(__m256i v) {
        if constexpr (std::is_same_v<T, std::int16_t>)
            return toFloat(_mm256_srai_epi32(v, 16));
        return toFloat(_mm256_srli_epi32(v, 16));
    }

    // Voxels x = i, i + 1 of the row at base + offset.
    static void pairRow(const SimdLanes& l, int offset, __m256& v0, __m256& v1) {
        const __m256i w = _mm256_i32gather_epi32(
            l.voxels, _mm256_add_epi32(l.base, _mm256_set1_epi32(offset)), 2);
        v0 = low16(w);
        v1 = high16(w);
    }

    // Voxels x = i - 1 .. i + 2 of the row at base + offset (e[0..3]).
    static void quadRow(const SimdLanes& l, int offset, __m256 e[4]) {
        const __m256i index = _mm256_add_epi32(l.base, _mm256_set1_epi32(offset - 1));
        const auto* p = reinterpret_cast<const long long*>(l.voxels);
        const __m256i lo = _mm256_i32gather_epi64(p, _mm256_castsi256_si128(index), 2);
        const __m256i hi = _mm256_i32gather_epi64(p, _mm256_extracti128_si256(index, 1), 2);
        // Each 64-bit lane holds two 32-bit pairs (x-1, x) and (x+1, x+2): sort them into a
        // vector of first pairs and one of second pairs, lanes 0..7.
        const __m256i order = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
        const __m256i a = _mm256_permutevar8x32_epi32(lo, order),
                      b = _mm256_permutevar8x32_epi32(hi, order);
        const __m256i first = _mm256_permute2x128_si256(a, b, 0x20),
                      second = _mm256_permute2x128_si256(a, b, 0x31);
        e[0] = low16(first);
        e[1] = high16(first);
        e[2] = low16(second);
        e[3] = high16(second);
    }

    const SimdShading& s_;
    int sy_ = 0, sz_ = 0;
    __m256 limit_[3];
};

#else
template <class T>
class SimdShader;
#endif

}  // namespace lucent::render::LUCENT_ISA
