// Per-sample conformance of the SIMD kernels with the scalar float sampler, their oracle (in
// the manner of Open VKL's vectorized-sampling tests): at random rays through real and
// synthetic 16-bit volumes, each of the 8 lanes' trilinear values and index-space gradients
// must match GridSampler<T, float> at the lane's position, the visibility mask must keep
// every lane the scalar classifier finds visible, and the bricked copy of the voxels must
// give the same lanes as the volume's own layout.
#include <gtest/gtest.h>
#include <lucent/io/open.h>
#include <lucent/transfer/presets.h>
#include <lucent/volume/phantom.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "render/appearance_tables.h"
#include "render/bricked_voxels.h"
#include "render/classifiers.h"
#include "render/kernels.h"
#include "support/test_support.h"

#if defined(__x86_64__)
#include <immintrin.h>

// The AVX2 kernels as kernels_avx2.cpp compiles them (render/kernels_avx2.cpp says why the
// shared headers come first).
#pragma GCC push_options
#pragma GCC target("avx2,fma,f16c")
#define LUCENT_ISA avx2
#define LUCENT_ISA_AVX2 1
#include "render/simd_filter.h"
#include "render/simd_shade.h"

namespace lucent::render::avx2 {
namespace {

#define LUCENT_REQUIRE_AVX2() \
    if (!cpuHasAvx2())        \
    GTEST_SKIP() << "the CPU has no AVX2 and FMA"

// The flags buildTables derives from a baked table (entry i: any opacity in i-2 .. i+3).
VisibilityFlags flagsOf(const transfer::BakedLookupTable& lut, bool intervals) {
    VisibilityFlags v;
    const auto& e = lut.entries();
    const auto count = static_cast<std::int64_t>(e.size());
    v.lower = float(lut.lowerValue());
    v.invBin = lut.inverseBinWidth();
    v.last = float(count - 1);
    v.flags.assign(e.size() + 1, 0);
    for (std::int64_t i = 0; i < count; ++i) {
        if (!(e[std::size_t(i)][3] > 0.0f))
            continue;
        for (std::int64_t k = std::max<std::int64_t>(0, i - 3); k <= std::min(count, i + 2); ++k)
            v.flags[std::size_t(k)] = 1;
    }
    if (intervals)
        v.buildIntervals();  // else intervalCount = 0: the gathered flags decide
    return v;
}

template <class T>
void expectConformance(const Volume& volume, const transfer::Appearance& appearance, int rays) {
    const Vec3i dims = volume.dims();
    const T* data = volume.voxels<T>().data();
    ASSERT_TRUE(SimdFilter<T>::usable(dims));
    const GridSampler<T, float> scalar(data, dims);
    const ValueRange range = volume.range();
    const double span = std::max(1.0, range.max - range.min);
    const auto lut = transfer::BakedLookupTable::bake(appearance, 0.5);
    const LutClassifier cls(lut);
    std::shared_ptr<const BrickedVoxels> bricks;
    if (BrickedVoxels::fits(dims))
        bricks = BrickedVoxels::build(reinterpret_cast<const std::uint16_t*>(data), dims, 1);

    std::mt19937 rng(20261221);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    int interiorLanes = 0;
    double worstValue = 0, worstGradient = 0;
    for (const bool intervals : {true, false}) {
        const VisibilityFlags vis = flagsOf(lut, intervals);
        const SimdFilter<T> flat(data, dims, vis, nullptr);
        SimdShading shading;  // the gradient reads only the filter's layout
        const SimdShader<T> shader(flat, dims, shading);
        for (int r = 0; r < rays; ++r) {
            // Origins a voxel beyond the box on every side (clamping), random directions and
            // steps of 0.1 .. 1.6 voxels.
            const float o[3] = {unit(rng) * float(dims.x + 1) - 1.0f,
                                unit(rng) * float(dims.y + 1) - 1.0f,
                                unit(rng) * float(dims.z + 1) - 1.0f};
            Vec3<float> dir{unit(rng) - 0.5f, unit(rng) - 0.5f, unit(rng) - 0.5f};
            dir = dir * (1.0f / std::max(1e-3f, length(dir)));
            const float d[3] = {dir.x, dir.y, dir.z};
            const float dt = 0.1f + 1.5f * unit(rng), offset = unit(rng);
            const std::int64_t i0 = std::int64_t(unit(rng) * 4.0f);
            const SimdLanes l = flat.lanes(i0, o, d, offset, dt);
            alignas(32) float x[8], y[8], z[8], v[8];
            _mm256_store_ps(x, l.x);
            _mm256_store_ps(y, l.y);
            _mm256_store_ps(z, l.z);
            _mm256_store_ps(v, l.value);
            const int mask = flat.mask(l);
            for (int k = 0; k < 8; ++k) {
                // The lane's position is the scalar ray's, clamped to the voxel centres.
                const float s = (float(i0 + k) + offset) * dt;
                EXPECT_NEAR(x[k], std::clamp(o[0] + d[0] * s, 0.0f, float(dims.x - 1)), 1e-4f);
                EXPECT_NEAR(y[k], std::clamp(o[1] + d[1] * s, 0.0f, float(dims.y - 1)), 1e-4f);
                EXPECT_NEAR(z[k], std::clamp(o[2] + d[2] * s, 0.0f, float(dims.z - 1)), 1e-4f);
                const float want = scalar.trilinear(x[k], y[k], z[k]);
                worstValue = std::max(worstValue, std::abs(double(v[k]) - double(want)) / span);
                std::array<float, 4> rgba;
                if (cls.visible(want, rgba)) {
                    EXPECT_TRUE(mask & (1 << k))
                        << "lane " << k << " value " << want << " is visible but filtered out";
                }
            }
            if (bricks) {
                const SimdFilter<T> brickedFilter(data, dims, vis, bricks.get());
                const SimdLanes b = brickedFilter.lanes(i0, o, d, offset, dt);
                alignas(32) float bv[8];
                _mm256_store_ps(bv, b.value);
                for (int k = 0; k < 8; ++k) EXPECT_EQ(bv[k], v[k]) << "bricked lane " << k;
                EXPECT_EQ(brickedFilter.mask(b), mask);
            }
            // Gradients where the SIMD shader takes them (a voxel from every face); the other
            // lanes read the first such lane's voxels, as in SimdShader::shade.
            auto interior = [&](int k) {
                return x[k] >= 1 && y[k] >= 1 && z[k] >= 1 && x[k] < float(dims.x - 2) &&
                       y[k] < float(dims.y - 2) && z[k] < float(dims.z - 2);
            };
            int first = -1;
            for (int k = 7; k >= 0; --k) first = interior(k) ? k : first;
            if (first < 0)
                continue;
            alignas(32) int base[8];
            _mm256_store_si256(reinterpret_cast<__m256i*>(base), l.base);
            for (int k = 0; k < 8; ++k) base[k] = interior(k) ? base[k] : base[first];
            SimdLanes safe = l;
            safe.base = _mm256_load_si256(reinterpret_cast<const __m256i*>(base));
            Lanes3 gi;
            shader.gradientIndex(safe, gi);
            alignas(32) float gx[8], gy[8], gz[8];
            _mm256_store_ps(gx, gi.x);
            _mm256_store_ps(gy, gi.y);
            _mm256_store_ps(gz, gi.z);
            for (int k = 0; k < 8; ++k) {
                if (!interior(k))
                    continue;
                ++interiorLanes;
                const Vec3<float> want = scalar.gradientIndexShared(x[k], y[k], z[k]);
                worstGradient = std::max({worstGradient, std::abs(double(gx[k] - want.x)) / span,
                                          std::abs(double(gy[k] - want.y)) / span,
                                          std::abs(double(gz[k] - want.z)) / span});
            }
        }
    }
    // Float rounding of the same arithmetic: far below a lookup-table bin (1/4096 of the range).
    EXPECT_LE(worstValue, 1e-6) << "trilinear values, relative to the value range";
    EXPECT_LE(worstGradient, 1e-6) << "gradients, relative to the value range";
    EXPECT_GT(interiorLanes, rays) << "too few interior lanes to test the gradient";
}

transfer::Appearance preset(const char* name) {
    auto a = transfer::loadPreset(name);
    EXPECT_TRUE(a) << name;
    return a ? *a : transfer::Appearance{};
}

TEST(SimdConformance, RandomInt16Volume) {
    LUCENT_REQUIRE_AVX2();
    VolumeGeometry g;
    g.dims = {37, 29, 23};
    auto v = Volume::create(g, VoxelType::Int16).value();
    std::mt19937 rng(7);
    for (auto& x : v.voxels<std::int16_t>()) x = std::int16_t(int(rng() % 3000) - 1000);
    expectConformance<std::int16_t>(v, preset("ct-bone"), 3000);
}

TEST(SimdConformance, HeadPhantomInt16AndUint16) {
    LUCENT_REQUIRE_AVX2();
    HeadPhantomOptions o;
    o.dims = {70, 80, 60};
    const Volume head = makeHeadPhantom(o).value();
    expectConformance<std::int16_t>(head, preset("ct-skin-bone"), 3000);
    auto u16 = Volume::create(head.geometry(), VoxelType::UInt16).value();
    auto src = head.voxels<std::int16_t>();
    auto dst = u16.voxels<std::uint16_t>();
    for (std::size_t i = 0; i < src.size(); ++i) dst[i] = std::uint16_t(int(src[i]) + 1024);
    auto app = preset("ct-skin-bone");
    app.shift(1024.0);
    expectConformance<std::uint16_t>(u16, app, 3000);
}

TEST(SimdConformance, RealCt) {
    LUCENT_REQUIRE_AVX2();
    LUCENT_REQUIRE_DATA(dir, "ct_head_phantom_philips_1mm_dicom");
    auto ct = io::open(dir);
    ASSERT_TRUE(ct) << ct.error().message;
    ASSERT_EQ(ct->type(), VoxelType::Int16);
    expectConformance<std::int16_t>(*ct, preset("ct-bone"), 5000);
}

}  // namespace
}  // namespace lucent::render::avx2
#pragma GCC pop_options

#else
TEST(SimdConformance, NoAvx2) {
    GTEST_SKIP() << "not x86-64: no AVX2 kernels";
}
#endif
