// The kernels written once over Lanes (include/lucent/volume/sampling.h): their AVX2
// instantiation lane by lane against the scalar one (Lanes<float>), on random inputs, for the
// trilinear value, the table lookup, the matrix product and Blinn-Phong; and SimdShader::shade
// (classification, gradient and shading of eight samples) against the scalar pipeline the
// composite kernel runs per sample (LutClassifier::visible, gradientIndexShared, blinnPhong).
// The scalar side is the baseline instantiation in namespace lucent (the portable kernels').
#include <gtest/gtest.h>
#include <lucent/transfer/presets.h>
#include <lucent/volume/phantom.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "render/appearance_tables.h"
#include "render/bricked_voxels.h"
#include "render/classifiers.h"
#include "render/kernels.h"

#if defined(__x86_64__)
#include <immintrin.h>

// The AVX2 kernels as kernels_avx2.cpp compiles them.
#pragma GCC push_options
#pragma GCC target("avx2,fma,f16c")
#define LUCENT_ISA avx2
#define LUCENT_ISA_AVX2 1
#include "render/lanes_avx2.h"
#include "render/simd_filter.h"
#include "render/simd_shade.h"

namespace lucent::render::avx2 {
namespace {

#define LUCENT_REQUIRE_AVX2() \
    if (!cpuHasAvx2())        \
    GTEST_SKIP() << "the CPU has no AVX2 and FMA"

using S = Lanes<float>;
using W = Lanes<Float8>;

struct Eight {
    alignas(32) float v[8];
    __m256 load() const { return _mm256_load_ps(v); }
    static Eight of(__m256 x) {
        Eight e;
        _mm256_store_ps(e.v, x);
        return e;
    }
};

// ndl^20 at i / size, size + 1 entries (as AppearanceTables' specular table).
std::vector<float> specularTable(int size) {
    std::vector<float> t(std::size_t(size) + 1);
    for (int i = 0; i <= size; ++i) t[std::size_t(i)] = float(std::pow(double(i) / size, 20.0));
    return t;
}

TEST(LaneKernels, Avx2LanesMatchTheScalarInstantiation) {
    LUCENT_REQUIRE_AVX2();
    std::mt19937 rng(1221);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), unit(0.0f, 1.0f);
    const int tableSize = 64;
    const auto spec = specularTable(tableSize);
    std::vector<float> table(257);
    for (auto& x : table) x = unit(rng);
    const PhongTerms k{0.15, 0.75, 0.25};
    const lucent::PhongTerms scalarK{0.15, 0.75, 0.25};
    double worst = 0;
    for (int round = 0; round < 2000; ++round) {
        Eight corner[8], f[3], gw[3], rgb[3], value;
        for (auto& c : corner)
            for (float& x : c.v) x = float(int(unit(rng) * 4000.0f) - 1000);
        for (auto* e : {&f[0], &f[1], &f[2]})
            for (float& x : e->v) x = unit(rng);
        for (auto& e : gw)
            for (float& x : e.v) x = round % 7 == 0 ? 0.0f : 300.0f * u(rng);  // also gm = 0
        for (auto& e : rgb)
            for (float& x : e.v) x = unit(rng);
        for (float& x : value.v) x = 1200.0f * u(rng);  // below and above the table
        const float light[3] = {0.48f, -0.6f, 0.64f}, weightScale = 0.01f;
        const float m[3][3] = {{0.9f, 0.1f, 0.0f}, {-0.1f, 0.8f, 0.05f}, {0.0f, 0.02f, 0.35f}};

        __m256 c8[8];
        for (int c = 0; c < 8; ++c) c8[c] = corner[c].load();
        const Eight tri = Eight::of(trilinearCorners<W>(c8, f[0].load(), f[1].load(), f[2].load()));
        __m256i ti;
        __m256 tf;
        tablePosition<W>(value.load(), -1000.0f, 0.1f, 255.0f, ti, tf);
        const Eight looked = Eight::of(tableLerp<W>(table.data(), ti, 1, tf));
        const __m256 gwIn[3] = {gw[0].load(), gw[1].load(), gw[2].load()};
        __m256 gwOut[3], shaded[3] = {rgb[0].load(), rgb[1].load(), rgb[2].load()};
        transformLanes<W>(m, gwIn, gwOut);
        blinnPhong<W>(
            gwOut, light, weightScale, k,
            [&](__m256 ndl) { return specularFromTable<W>(spec.data(), tableSize, ndl); }, shaded);
        const Eight mOut[3] = {Eight::of(gwOut[0]), Eight::of(gwOut[1]), Eight::of(gwOut[2])};
        const Eight lit[3] = {Eight::of(shaded[0]), Eight::of(shaded[1]), Eight::of(shaded[2])};

        for (int lane = 0; lane < 8; ++lane) {
            float c1[8];
            for (int c = 0; c < 8; ++c) c1[c] = corner[c].v[lane];
            const float want =
                lucent::trilinearCorners<S>(c1, f[0].v[lane], f[1].v[lane], f[2].v[lane]);
            EXPECT_NEAR(tri.v[lane], want, 1e-3f) << "trilinear, lane " << lane;
            int i;
            float fs;
            lucent::tablePosition<S>(value.v[lane], -1000.0f, 0.1f, 255.0f, i, fs);
            EXPECT_NEAR(looked.v[lane], lucent::tableLerp<S>(table.data(), i, 1, fs), 1e-5f)
                << lane;
            const float g1[3] = {gw[0].v[lane], gw[1].v[lane], gw[2].v[lane]};
            float g1w[3], c3[3] = {rgb[0].v[lane], rgb[1].v[lane], rgb[2].v[lane]};
            lucent::transformLanes<S>(m, g1, g1w);
            for (int a = 0; a < 3; ++a) EXPECT_NEAR(mOut[a].v[lane], g1w[a], 1e-3f) << a;
            lucent::blinnPhong<S>(
                g1w, light, weightScale, scalarK,
                [&](float ndl) {
                    return lucent::specularFromTable<S>(spec.data(), tableSize, ndl);
                },
                c3);
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(double(lit[c].v[lane]) - double(c3[c])));
        }
    }
    EXPECT_LE(worst, 1e-5) << "shaded colour";
}

// SimdShader::shade against the scalar classification, gradient and shading of each lane.
template <class T>
void expectShading(const Volume& volume, const transfer::Appearance& appearance, int rays) {
    const Vec3i dims = volume.dims();
    const T* data = volume.voxels<T>().data();
    const GridSampler<T, float> scalar(data, dims);
    const auto lut = transfer::BakedLookupTable::bake(appearance, 0.5);
    const LutClassifier cls(lut);
    VisibilityFlags vis;  // no flags: every lane in the mask is shaded
    vis.lower = cls.lower();
    vis.invBin = cls.inverseBinWidth();
    vis.last = cls.lastEntry();
    const SimdFilter<T> filter(data, dims, vis, nullptr);
    const int tableSize = 64;
    const auto spec = specularTable(tableSize);
    SimdShading s;
    s.alpha = cls.alphaTable();
    s.rgb = cls.rgbTable();
    s.lower = cls.lower();
    s.invBin = cls.inverseBinWidth();
    s.last = cls.lastEntry();
    const float m[3][3] = {{0.8f, 0.0f, 0.1f}, {0.0f, 0.8f, 0.0f}, {0.05f, 0.0f, 0.4f}};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) s.gradientWorldFromIndex[r][c] = m[r][c];
    s.phong = {0.15, 0.75, 0.25};
    const lucent::PhongTerms phong{0.15, 0.75, 0.25};
    s.specularTable = spec.data();
    s.specularTableSize = tableSize;
    const SimdShader<T> shader(filter, dims, s);

    std::mt19937 rng(20261222);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const float light[3] = {0.0f, -0.6f, 0.8f}, weightScale = 1.0f / 40.0f;
    int shaded = 0;
    double worst = 0;
    for (int r = 0; r < rays; ++r) {
        const float o[3] = {2 + unit(rng) * float(dims.x - 5), 2 + unit(rng) * float(dims.y - 5),
                            2 + unit(rng) * float(dims.z - 5)};
        Vec3<float> dir{unit(rng) - 0.5f, unit(rng) - 0.5f, unit(rng) - 0.5f};
        dir = dir * (0.2f / std::max(1e-3f, length(dir)));  // 8 lanes within 1.6 voxels
        const float d[3] = {dir.x, dir.y, dir.z};
        const SimdLanes l = filter.lanes(0, o, d, unit(rng), 1.0f);
        SimdRgba rgba;
        if (!shader.shade(l, 0xFF, light, weightScale, rgba))
            continue;  // a lane next to the border: the scalar kernel's
        alignas(32) float x[8], y[8], z[8], v[8];
        _mm256_store_ps(x, l.x);
        _mm256_store_ps(y, l.y);
        _mm256_store_ps(z, l.z);
        _mm256_store_ps(v, l.value);
        for (int k = 0; k < 8; ++k) {
            std::array<float, 4> want{};
            if (!cls.visible(v[k], want)) {
                EXPECT_EQ(rgba[3][k], 0.0f) << "lane " << k;
                continue;
            }
            ++shaded;
            EXPECT_NEAR(rgba[3][k], want[3], 1e-6f) << "opacity, lane " << k;
            const Vec3<float> gi = scalar.gradientIndexShared(x[k], y[k], z[k]);
            const float in[3] = {gi.x, gi.y, gi.z};
            float gw[3], col[3] = {want[0], want[1], want[2]};
            lucent::transformLanes<S>(m, in, gw);
            lucent::blinnPhong<S>(
                gw, light, weightScale, phong,
                [&](float ndl) {
                    return lucent::specularFromTable<S>(spec.data(), tableSize, ndl);
                },
                col);
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(double(rgba[c][k]) - double(col[c])));
        }
    }
    EXPECT_GT(shaded, rays / 2) << "too few visible lanes";
    EXPECT_LE(worst, 1e-5) << "shaded colour (linear, 0..1)";
}

TEST(LaneKernels, SimdShaderMatchesTheScalarPipeline) {
    LUCENT_REQUIRE_AVX2();
    HeadPhantomOptions o;
    o.dims = {70, 80, 60};
    const Volume head = makeHeadPhantom(o).value();
    auto app = transfer::loadPreset("ct-skin-bone");
    ASSERT_TRUE(app);
    expectShading<std::int16_t>(head, *app, 3000);
    auto u16 = Volume::create(head.geometry(), VoxelType::UInt16).value();
    auto src = head.voxels<std::int16_t>();
    auto dst = u16.voxels<std::uint16_t>();
    for (std::size_t i = 0; i < src.size(); ++i) dst[i] = std::uint16_t(int(src[i]) + 1024);
    app->shift(1024.0);
    expectShading<std::uint16_t>(u16, *app, 3000);
}

}  // namespace
}  // namespace lucent::render::avx2
#pragma GCC pop_options

#else
TEST(LaneKernels, NoAvx2) {
    GTEST_SKIP() << "not x86-64: no AVX2 lanes";
}
#endif
