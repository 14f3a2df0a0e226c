// The SIMD filter's addressing of layouts of 2^31 voxels or more (SimdLanes::origin: a 64-bit
// origin per 8 lanes, 32-bit offsets from it; lanes too far apart read one by one), taken on
// a small volume by lowering the size from which it applies: the lanes must address the very
// voxels the 32-bit indices do and give bit-identical values and gradients, in the bricked and
// the volume's own layout. The large volumes themselves: large_volume_test.cpp.
#include <gtest/gtest.h>
#include <lucent/transfer/presets.h>
#include <lucent/volume/phantom.h>

#include <cstdint>
#include <random>

#include "render/appearance_tables.h"
#include "render/bricked_voxels.h"
#include "render/kernels.h"

#if defined(__x86_64__)
#include <immintrin.h>

#pragma GCC push_options
#pragma GCC target("avx2,fma,f16c")
#define LUCENT_ISA avx2
#define LUCENT_ISA_AVX2 1
#include "render/simd_filter.h"
#include "render/simd_shade.h"

namespace lucent::render::avx2 {
namespace {

VisibilityFlags allVisible() {
    VisibilityFlags v;
    v.lower = -2000;
    v.invBin = 1;
    v.last = 4;
    v.flags.assign(6, 1);
    return v;
}

// wideFrom for a layout: offsets up to `spread` voxels apart stay near, wider ones are far.
std::int64_t limitFor(const Vec3i& dims, const BrickedVoxels* bricks, std::int64_t spread) {
    if (!bricks)
        return (spread + 3) * (1 + dims.x + dims.x * dims.y) + 1;
    const Vec3i nb = bricks->brickDims();
    const std::int64_t bv = BrickedVoxels::kBrickVoxels;
    return (spread / BrickedVoxels::kCells + 2) * (1 + nb.x + nb.x * nb.y) * bv + bv;
}

template <class T>
void expectSameLanes(const Volume& volume) {
    const Vec3i dims = volume.dims();
    const T* data = volume.voxels<T>().data();
    const auto bricks = BrickedVoxels::build(reinterpret_cast<const std::uint16_t*>(data), dims, 1);
    ASSERT_TRUE(bricks);
    const VisibilityFlags vis = allVisible();
    SimdShading shading;
    std::mt19937 rng(20);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    int near = 0, far = 0;
    for (const BrickedVoxels* b : {static_cast<const BrickedVoxels*>(nullptr), bricks.get()}) {
        const SimdFilter<T> narrow(data, dims, vis, b);
        const SimdFilter<T> wide(data, dims, vis, b, limitFor(dims, b, 20));
        const SimdShader<T> narrowShader(narrow, dims, shading), wideShader(wide, dims, shading);
        for (int r = 0; r < 4000; ++r) {
            const float o[3] = {unit(rng) * float(dims.x), unit(rng) * float(dims.y),
                                unit(rng) * float(dims.z)};
            Vec3<float> dir{unit(rng) - 0.5f, unit(rng) - 0.5f, unit(rng) - 0.5f};
            dir = dir * (1.0f / std::max(1e-3f, length(dir)));
            const float d[3] = {dir.x, dir.y, dir.z};
            // Steps of 0.1 .. 1.6 voxels stay near; 4 .. 8 voxels give far lanes.
            const float dt = r % 2 ? 0.1f + 1.5f * unit(rng) : 4.0f + 4.0f * unit(rng);
            const float offset = unit(rng);
            const SimdLanes n = narrow.lanes(0, o, d, offset, dt);
            const SimdLanes w = wide.lanes(0, o, d, offset, dt);
            alignas(32) float nv[8], wv[8];
            _mm256_store_ps(nv, n.value);
            _mm256_store_ps(wv, w.value);
            for (int k = 0; k < 8; ++k) ASSERT_EQ(nv[k], wv[k]) << "lane " << k << " ray " << r;
            ASSERT_EQ(n.origin,
                      reinterpret_cast<const int*>(b ? static_cast<const void*>(b->data()) : data));
            if (!w.origin) {
                ++far;
                SimdRgba rgba;
                const float light[3] = {0, 0, 1};
                EXPECT_FALSE(wideShader.shade(w, 0xFF, light, 1, rgba));
                continue;
            }
            ++near;
            alignas(32) int nb[8], wb[8];
            _mm256_store_si256(reinterpret_cast<__m256i*>(nb), n.base);
            _mm256_store_si256(reinterpret_cast<__m256i*>(wb), w.base);
            for (int k = 0; k < 8; ++k) {
                ASSERT_EQ(reinterpret_cast<const T*>(n.origin) + nb[k],
                          reinterpret_cast<const T*>(w.origin) + wb[k])
                    << "lane " << k;
            }
            // Gradients where the shader takes them: every lane a voxel inside each face.
            alignas(32) float x[8], y[8], z[8];
            _mm256_store_ps(x, n.x);
            _mm256_store_ps(y, n.y);
            _mm256_store_ps(z, n.z);
            bool inside = true;
            for (int k = 0; k < 8; ++k) {
                inside = inside && x[k] >= 1 && y[k] >= 1 && z[k] >= 1 &&
                         x[k] < float(dims.x - 2) && y[k] < float(dims.y - 2) &&
                         z[k] < float(dims.z - 2);
            }
            if (!inside)
                continue;
            Lanes3 gn, gw;
            narrowShader.gradientIndex(n, gn);
            wideShader.gradientIndex(w, gw);
            alignas(32) float a[8], c[8];
            for (const auto& [p, q] : {std::pair{gn.x, gw.x}, {gn.y, gw.y}, {gn.z, gw.z}}) {
                _mm256_store_ps(a, p);
                _mm256_store_ps(c, q);
                for (int k = 0; k < 8; ++k) ASSERT_EQ(a[k], c[k]) << "gradient lane " << k;
            }
        }
    }
    EXPECT_GT(near, 1000);
    EXPECT_GT(far, 1000);
}

TEST(WideAddressing, SameVoxelsAndValuesAsThirtyTwoBitIndices) {
    if (!cpuHasAvx2())
        GTEST_SKIP() << "the CPU has no AVX2 and FMA";
    HeadPhantomOptions o;
    o.dims = {70, 80, 60};
    const Volume head = makeHeadPhantom(o).value();
    expectSameLanes<std::int16_t>(head);
    auto u16 = Volume::create(head.geometry(), VoxelType::UInt16).value();
    auto src = head.voxels<std::int16_t>();
    auto dst = u16.voxels<std::uint16_t>();
    for (std::size_t i = 0; i < src.size(); ++i) dst[i] = std::uint16_t(int(src[i]) + 1024);
    expectSameLanes<std::uint16_t>(u16);
}

}  // namespace
}  // namespace lucent::render::avx2
#pragma GCC pop_options

#else
TEST(WideAddressing, NoAvx2) {
    GTEST_SKIP() << "x86-64 only";
}
#endif
