// MIP and MinIP skip the bricks whose bound (maximum, minimum) cannot beat the ray's running
// extreme (projection.h: the neighbour's guess, the most extreme brick first, then the bricks
// that can still beat it). That is exact: the projected value of every pixel is the same float
// as the brute-force extreme over all of the ray's samples (skipping off: the same sample
// lattice and sampler, every sample taken), on synthetic volumes that drive each of the three
// searches and on the real CT.
#include <gtest/gtest.h>
#include <lucent/io/open.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <utility>

#include "render_test_util.h"
#include "support/test_support.h"

namespace lucent::render {
namespace {

// int16 voxels from f(i, j, k), with the given spacing (int16: the SIMD and bricked paths).
std::shared_ptr<const Volume> int16Volume(
    Vec3i dims,
    Vec3d spacingMm,
    const std::function<int(std::int64_t, std::int64_t, std::int64_t)>& f) {
    VolumeGeometry g;
    g.dims = dims;
    g.spacingMm = spacingMm;
    auto v = Volume::create(g, VoxelType::Int16).value();
    auto voxels = v.voxels<std::int16_t>();
    std::size_t n = 0;
    for (std::int64_t k = 0; k < dims.z; ++k) {
        for (std::int64_t j = 0; j < dims.y; ++j) {
            for (std::int64_t i = 0; i < dims.x; ++i)
                voxels[n++] = static_cast<std::int16_t>(f(i, j, k));
        }
    }
    return std::make_shared<const Volume>(std::move(v));
}

std::uint32_t hash(std::int64_t i, std::int64_t j, std::int64_t k) {
    std::uint32_t h = std::uint32_t(i) * 0x9E3779B1u ^ std::uint32_t(j) * 0x85EBCA77u ^
                      std::uint32_t(k) * 0xC2B2AE3Du;
    h ^= h >> 16;
    h *= 0x85EBCA6Bu;
    h ^= h >> 13;
    return h;
}

// Low noise with sparse bright and dark spikes: each brick's bound is set by a spike or two,
// and neighbouring rays often meet different spikes, so guesses fail and the full search runs
// (nearly every brick beats the running extreme: skipping saves nothing here, and must not
// sample anything twice).
std::shared_ptr<const Volume> spikyVolume() {
    return int16Volume({72, 64, 40}, {0.8, 0.8, 2.0}, [](auto i, auto j, auto k) {
        const std::uint32_t h = hash(i, j, k);
        if (h % 97 == 0)
            return 1500 + int(h >> 22);
        if (h % 89 == 0)
            return -1500 - int(h >> 22);
        return int(h >> 26) - 32;
    });
}

// Alternate columns of bright and faint tissue along x: a pixel's left neighbour has a very
// different extreme, so the guess pass fails on about every other ray.
std::shared_ptr<const Volume> stripedVolume() {
    return int16Volume({80, 48, 48}, {1, 1, 1}, [](auto i, auto j, auto k) {
        const int base = (i / 3) % 2 ? 1200 : -600;
        return base + int(hash(i, j, k) >> 24) - 128;
    });
}

// Every pixel's projected value bit for bit and the image byte for byte against the brute
// force, taking at most maxShare of its samples (a little over 1 where nothing can be skipped:
// bricks sampled one by one share their border samples).
void expectExact(const SceneSetup& setup, const std::string& what, double maxShare) {
    auto brute = setup;
    brute.scene.quality.emptySpaceSkipping = false;
    const auto all = renderImage(brute.scene, brute.params).value();
    // One-shot (the volume's own layout) and the Renderer (bricked voxels, cached grid).
    Renderer renderer;
    for (int pass = 0; pass < 2; ++pass) {
        const auto fast = pass == 0 ? renderImage(setup.scene, setup.params).value()
                                    : renderer.render(setup.scene, setup.params).value();
        const std::string label = what + (pass == 0 ? " (one-shot)" : " (Renderer)");
        ASSERT_EQ(fast.values.size(), all.values.size()) << label;
        std::size_t differ = 0;
        for (std::size_t i = 0; i < all.values.size(); ++i) {
            if (std::memcmp(&fast.values[i], &all.values[i], sizeof(float)) != 0)
                ++differ;
        }
        EXPECT_EQ(differ, 0u) << label << ": pixels whose projected value differs";
        EXPECT_EQ(fast.image.rgba, all.image.rgba) << label;
        EXPECT_LE(double(fast.stats.samples), maxShare * double(all.stats.samples)) << label;
    }
}

SceneSetup orbit(const std::shared_ptr<const Volume>& volume,
                 const char* preset,
                 const char* mode,
                 int size,
                 double azimuth,
                 double elevation) {
    RenderOptions o;
    o.preset = preset;
    o.mode = renderModeFromString(mode);
    o.width = o.height = size;
    o.azimuthDeg = azimuth;
    o.elevationDeg = elevation;
    return buildScene(volume, o).value();
}

TEST(MipExactness, SyntheticVolumesEqualTheBruteForceExtreme) {
    for (const auto& [name, volume] :
         {std::pair{"spiky", spikyVolume()}, std::pair{"striped", stripedVolume()}}) {
        for (const char* mode : {"mip", "minip"}) {
            for (double az : {0.0, 33.0, 90.0}) {
                auto setup = orbit(volume, "ct-mip", mode, 72, az, 21);
                const std::string what =
                    std::string(name) + " " + mode + " azimuth " + std::to_string(int(az));
                expectExact(setup, what, 1.01);
                // The portable kernels and jitter follow the same skipping.
                setup.params.simd = false;
                setup.scene.quality.jitter = true;
                expectExact(setup, what + " scalar, jittered", 1.01);
            }
        }
    }
}

// A ray crossing more bricks than the most-extreme-first search keeps (512) falls back to the
// walk in ray order: a 1200-slice column of 4 mm slices (bricks 2 slices tall) seen end-on.
TEST(MipExactness, RaysThroughMoreBricksThanTheSearchKeeps) {
    const auto column = int16Volume({12, 10, 1200}, {1, 1, 4}, [](auto i, auto j, auto k) {
        const std::uint32_t h = hash(i, j, k);
        return h % 211 == 0 ? 2000 - int(k) : int(h >> 25) - 64 + int(k % 300);
    });
    for (RenderMode mode : {RenderMode::Mip, RenderMode::MinIp}) {
        SceneSetup setup;
        setup.scene.volume = column;
        setup.scene.mode = mode;
        setup.scene.camera = testutil::axisCamera(*column);
        setup.scene.quality.jitter = false;
        setup.params.width = 12;
        setup.params.height = 10;
        expectExact(setup, std::string("column ") + toString(mode), 1.01);
    }
}

TEST(MipExactness, RealCtEqualsTheBruteForceExtreme) {
    LUCENT_REQUIRE_DATA(dir, "ct_head_phantom_philips_1mm_dicom");
    auto opened = io::open(dir);
    ASSERT_TRUE(opened) << opened.error().message;
    const auto ct = std::make_shared<const Volume>(std::move(opened).value());
    for (const char* mode : {"mip", "minip"}) {
        for (double az : {0.0, 50.0}) {
            expectExact(orbit(ct, "ct-mip", mode, 128, az, 10),
                        std::string("CT ") + mode + " azimuth " + std::to_string(int(az)), 0.6);
        }
    }
}

}  // namespace
}  // namespace lucent::render
