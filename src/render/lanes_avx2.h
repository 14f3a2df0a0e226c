// Private to the render module: eight float lanes in an AVX2 register, the SIMD instantiation
// of the kernels written once over Lanes (include/lucent/volume/sampling.h). Each operation is
// the one intrinsic the hand-written kernels used, so their results are unchanged.
#pragma once

#include <lucent/volume/sampling.h>

#include "render/isa.h"
#include "render/lane_kernels.h"

#if LUCENT_ISA_AVX2
#include <immintrin.h>

namespace lucent {

// The key of the specialisation (__m256 itself as a template argument loses its attributes).
struct Float8;

template <class Isa>
struct Lanes<Float8, Isa> {
    using V = __m256;
    using I = __m256i;
    using Mask = __m256;
    static V set(double x) { return _mm256_set1_ps(float(x)); }
    static V add(V a, V b) { return _mm256_add_ps(a, b); }
    static V sub(V a, V b) { return _mm256_sub_ps(a, b); }
    static V mul(V a, V b) { return _mm256_mul_ps(a, b); }
    static V div(V a, V b) { return _mm256_div_ps(a, b); }
    static V fma(V a, V b, V c) { return _mm256_fmadd_ps(a, b, c); }
    static V min(V a, V b) { return _mm256_min_ps(a, b); }
    static V max(V a, V b) { return _mm256_max_ps(a, b); }
    static V abs(V a) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a); }
    static V sqrt(V a) { return _mm256_sqrt_ps(a); }
    static Mask greater(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_GT_OQ); }
    static V keep(Mask m, V a) { return _mm256_and_ps(m, a); }
    static I truncate(V a) { return _mm256_cvttps_epi32(a); }
    static V toReal(I i) { return _mm256_cvtepi32_ps(i); }
    static I addInt(I i, int k) { return _mm256_add_epi32(i, _mm256_set1_epi32(k)); }
    static I minInt(I i, int k) { return _mm256_min_epi32(i, _mm256_set1_epi32(k)); }
    static V gather(const float* table, I i) { return _mm256_i32gather_ps(table, i, 4); }
};

}  // namespace lucent
#endif
