// The SIMD kernels' per-chunk addressing (simd_filter.h), which volumes of 2^32 voxels or more
// need (each chunk of 8 samples reads from its first sample's slice with 32-bit indices
// relative to it): forced on small volumes, it must give the lanes, gradients and images of
// the one-base addressing bit for bit. Which volumes take which addressing is checked on
// dims alone, so no test needs gigabytes (LargeVolume.* renders a real one, opt-in).
#include <gtest/gtest.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/volume/phantom.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>

#include "render/appearance_tables.h"
#include "render/kernels.h"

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

bool sameBits(__m256 a, __m256 b) {
    alignas(32) float x[8], y[8];
    _mm256_store_ps(x, a);
    _mm256_store_ps(y, b);
    return std::memcmp(x, y, sizeof x) == 0;
}

TEST(SimdChunkAddressing, WhichVolumesTakeWhichAddressing) {
    using F = SimdFilter<std::int16_t>;
    // One base up to ~2^32 voxels (2048 x 2048 x 600, as before).
    EXPECT_TRUE(F::oneBase({2048, 2048, 600}));
    EXPECT_TRUE(F::oneBase({512, 512, 512}));
    // 2^32 voxels and more: per chunk, as long as a chunk's slices fit in +-2^31 voxels.
    EXPECT_FALSE(F::oneBase({2048, 2048, 1024}));
    EXPECT_TRUE(F::usable({2048, 2048, 1024}));
    EXPECT_TRUE(F::usable({2048, 2048, 1024}, 400));
    EXPECT_FALSE(F::usable({2048, 2048, 1024}, 600));  // steps of ~75 slices: scalar kernels
    EXPECT_TRUE(F::usable({4096, 4096, 4096}));        // 128 GiB
    EXPECT_FALSE(F::usable({1 << 15, 1 << 15, 8}));    // a slice of 2^30 voxels
    EXPECT_FALSE(F::usable({1, 2048, 2048}));
    EXPECT_FALSE(F::usable({2048, 2048, 1024}, std::nan("")));
}

// Random rays through a 16-bit volume: the per-chunk lanes equal the one-base lanes exactly.
template <class T>
void expectSameLanes(const Volume& volume, int rays) {
    const Vec3i dims = volume.dims();
    const T* data = volume.voxels<T>().data();
    VisibilityFlags vis;
    vis.lower = -1024;
    vis.invBin = 0.25f;
    vis.last = 1023;
    vis.flags.assign(1025, 0);
    for (std::size_t i = 300; i < 700; ++i) vis.flags[i] = 1;
    const SimdFilter<T> one(data, dims, vis, nullptr);
    const SimdFilter<T> chunked(data, dims, vis, nullptr, true);
    ASSERT_FALSE(one.perChunk());
    ASSERT_TRUE(chunked.perChunk());
    SimdShading shading;
    const SimdShader<T> shadeOne(one, dims, shading), shadeChunked(chunked, dims, shading);
    std::mt19937 rng(20261222);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    int gradients = 0;
    for (int r = 0; r < rays; ++r) {
        const float o[3] = {unit(rng) * float(dims.x + 1) - 1.0f,
                            unit(rng) * float(dims.y + 1) - 1.0f,
                            unit(rng) * float(dims.z + 1) - 1.0f};
        // Every other ray mostly along z, either way (chunks crossing many slices, indices
        // below the chunk's first slice), steps of 0.1 .. 4 voxels.
        Vec3<float> dir{unit(rng) - 0.5f, unit(rng) - 0.5f, unit(rng) - 0.5f};
        if (r % 2)
            dir.z = dir.z < 0 ? -4.0f : 4.0f;
        dir = dir * (1.0f / std::max(1e-3f, length(dir)));
        const float d[3] = {dir.x, dir.y, dir.z};
        const float dt = 0.1f + 3.9f * unit(rng), offset = unit(rng);
        const std::int64_t i0 = std::int64_t(unit(rng) * 8.0f);
        const SimdLanes a = one.lanes(i0, o, d, offset, dt);
        const SimdLanes b = chunked.lanes(i0, o, d, offset, dt);
        ASSERT_TRUE(sameBits(a.value, b.value)) << "ray " << r;
        EXPECT_EQ(one.mask(a), chunked.mask(b)) << "ray " << r;
        // The gradient where the shader takes it: every lane one voxel from the faces.
        alignas(32) float x[8], y[8], z[8];
        _mm256_store_ps(x, a.x);
        _mm256_store_ps(y, a.y);
        _mm256_store_ps(z, a.z);
        bool interior = true;
        for (int k = 0; k < 8; ++k) {
            interior = interior && x[k] >= 1 && y[k] >= 1 && z[k] >= 1 &&
                       x[k] < float(dims.x - 2) && y[k] < float(dims.y - 2) &&
                       z[k] < float(dims.z - 2);
        }
        if (!interior)
            continue;
        ++gradients;
        Lanes3 ga, gb;
        shadeOne.gradientIndex(a, ga);
        shadeChunked.gradientIndex(b, gb);
        EXPECT_TRUE(sameBits(ga.x, gb.x) && sameBits(ga.y, gb.y) && sameBits(ga.z, gb.z))
            << "ray " << r;
    }
    EXPECT_GT(gradients, rays / 20) << "too few interior chunks to test the gradient";
}

TEST(SimdChunkAddressing, LanesAndGradientsEqualTheOneBaseOnes) {
    LUCENT_REQUIRE_AVX2();
    HeadPhantomOptions o;
    o.dims = {45, 38, 52};
    const Volume head = makeHeadPhantom(o).value();
    expectSameLanes<std::int16_t>(head, 4000);
    auto u16 = Volume::create(head.geometry(), VoxelType::UInt16).value();
    auto src = head.voxels<std::int16_t>();
    auto dst = u16.voxels<std::uint16_t>();
    for (std::size_t i = 0; i < src.size(); ++i) dst[i] = std::uint16_t(int(src[i]) + 1024);
    expectSameLanes<std::uint16_t>(u16, 4000);
}

RenderOptions options(const char* preset, const char* mode, double azimuth) {
    RenderOptions o;
    o.preset = preset;
    o.mode = renderModeFromString(mode);
    o.width = o.height = 64;
    o.azimuthDeg = azimuth;
    o.elevationDeg = 35;
    return o;
}

// Whole frames through the dispatched kernels: the same bytes with either addressing.
TEST(SimdChunkAddressing, ImagesAreByteIdentical) {
    LUCENT_REQUIRE_AVX2();
    HeadPhantomOptions o;
    o.dims = {60, 70, 50};
    o.spacingMm = {3.0, 3.0, 3.5};
    const auto head = std::make_shared<const Volume>(makeHeadPhantom(o).value());
    for (const char* preset : {"ct-bone", "ct-skin-bone"}) {
        for (const char* mode : {"composite", "mip", "minip", "isosurface"}) {
            for (double az : {0.0, 55.0, 180.0}) {
                auto setup = buildScene(head, options(preset, mode, az)).value();
                const auto oneBase = renderImage(setup.scene, setup.params).value();
                setSimdPerChunkAddressing(true);
                const auto chunked = renderImage(setup.scene, setup.params);
                setSimdPerChunkAddressing(false);
                ASSERT_TRUE(chunked);
                EXPECT_EQ(oneBase.image.rgba, chunked->image.rgba)
                    << preset << " " << mode << " azimuth " << az;
                EXPECT_EQ(oneBase.stats.samples, chunked->stats.samples);
            }
        }
    }
}

}  // namespace
}  // namespace lucent::render::avx2
#pragma GCC pop_options

#else
TEST(SimdChunkAddressing, NoAvx2) {
    GTEST_SKIP() << "not x86-64: no AVX2 kernels";
}
#endif
