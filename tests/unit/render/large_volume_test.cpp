// A volume of more than 2^31 voxels (2048 x 2048 x 560 int16, 4.4 GiB, plus its 7.3 GiB
// bricked copy): rendered from its bricks and from its own layout, resliced and turned into a
// surface, each checked against a sphere at the far corner whose silhouette, section and
// surface are known analytically (no 32-bit index may overflow on the way there). It needs
// ~13 GiB, so it runs only with LUCENT_LARGE_TESTS=1 (and enough memory available).
#include <gtest/gtest.h>
#include <lucent/core/parallel.h>
#include <lucent/mpr/reslice.h>
#include <lucent/render/renderer.h>
#include <lucent/surface/isosurface.h>
#include <lucent/transfer/presets.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

namespace lucent {
namespace {

constexpr std::int64_t kNx = 2048, kNy = 2048, kNz = 560;
constexpr double kRadius = 16;  // mm = voxels (1 mm spacing)
// Index = world (origin 0). Slices from 512 on lie past voxel 2^31: the whole ball does.
const Vec3d kCentre{kNx - 49.0, kNy - 49.0, kNz - 30.0};

bool largeTestsOn() {
    const char* e = std::getenv("LUCENT_LARGE_TESTS");
    return e && std::string_view(e) == "1";
}

// Air (-1000) with a ball of 1000 inside kRadius of kCentre.
std::shared_ptr<const Volume> sphereVolume() {
    VolumeGeometry g;
    g.dims = {kNx, kNy, kNz};
    auto v = Volume::createForOverwrite(g, VoxelType::Int16, std::uint64_t(16) << 30);
    if (!v)
        return nullptr;
    auto voxels = v->voxels<std::int16_t>();
    parallelFor(kNz, [&](std::int64_t k) {
        std::int16_t* slice = voxels.data() + k * kNx * kNy;
        std::fill_n(slice, kNx * kNy, std::int16_t(-1000));
        const double dz = double(k) - kCentre.z;
        if (std::abs(dz) > kRadius)
            return;
        for (std::int64_t j = 0; j < kNy; ++j) {
            for (std::int64_t i = 0; i < kNx; ++i) {
                const double dx = double(i) - kCentre.x, dy = double(j) - kCentre.y;
                if (dx * dx + dy * dy + dz * dz <= kRadius * kRadius)
                    slice[j * kNx + i] = 1000;
            }
        }
    });
    return std::make_shared<const Volume>(std::move(v).value());
}

// A parallel view down the z axis onto the sphere: pixels within kRadius - 2 of the image
// centre must be covered, those beyond kRadius + 2 not (pixel size 0.5 mm).
void expectDisk(const render::RenderResult& r, bool mip) {
    int inside = 0, outside = 0;
    for (int y = 0; y < r.image.height; ++y) {
        for (int x = 0; x < r.image.width; ++x) {
            const double px = (x + 0.5 - r.image.width / 2.0) * 0.5;
            const double py = (y + 0.5 - r.image.height / 2.0) * 0.5;
            const double d = std::hypot(px, py);
            const float v = r.values[std::size_t(y) * std::size_t(r.image.width) + std::size_t(x)];
            const bool covered = mip ? v > 0 : v > 0.5f;
            if (d < kRadius - 2) {
                EXPECT_TRUE(covered) << "pixel " << x << "," << y << " value " << v;
                ++inside;
            } else if (d > kRadius + 2) {
                EXPECT_FALSE(covered) << "pixel " << x << "," << y << " value " << v;
                ++outside;
            }
        }
    }
    EXPECT_GT(inside, 2000);
    EXPECT_GT(outside, 2000);
}

render::Scene sceneOf(std::shared_ptr<const Volume> volume, render::RenderMode mode) {
    render::Scene s;
    s.volume = std::move(volume);
    s.appearance = transfer::loadPreset("ct-bone").value();
    s.mode = mode;
    s.camera.parallel = true;
    s.camera.parallelScale = 50;  // 200 px of 0.5 mm
    s.camera.focalPoint = kCentre;
    s.camera.position = kCentre - Vec3d{0, 0, 1000};
    s.camera.viewUp = {0, -1, 0};
    return s;
}

TEST(LargeVolume, RendersReslicesAndExtractsASphereAtTheFarCorner) {
    if (!largeTestsOn())
        GTEST_SKIP() << "set LUCENT_LARGE_TESTS=1 (needs ~13 GiB)";
    const std::uint64_t need = std::uint64_t(17) << 30;  // 13 GiB and 4 to spare
    if (availableMemoryBytes() < need)
        GTEST_SKIP() << "less than 17 GiB of memory available";
    auto volume = sphereVolume();
    ASSERT_TRUE(volume);
    ASSERT_GT((kCentre.z - kRadius) * kNx * kNy, double(std::int64_t(1) << 31));

    render::RenderParams params;
    params.width = params.height = 200;
    std::vector<std::vector<std::uint8_t>> images;
    for (const auto mode : {render::RenderMode::Mip, render::RenderMode::Composite}) {
        render::Renderer bricked;  // builds the bricked copy: memory allows it
        auto a = bricked.render(sceneOf(volume, mode), params);
        ASSERT_TRUE(a) << a.error().message;
        expectDisk(*a, mode == render::RenderMode::Mip);
        images.push_back(a->image.rgba);
    }
    {
        // Too little memory for the copy: the SIMD kernels read the volume's own layout
        // (voxels the same, so the images are too).
        ::setenv("LUCENT_AVAILABLE_MEMORY_MB", "1", 1);
        std::size_t n = 0;
        for (const auto mode : {render::RenderMode::Mip, render::RenderMode::Composite}) {
            render::Renderer flat;
            auto b = flat.render(sceneOf(volume, mode), params);
            ASSERT_TRUE(b) << b.error().message;
            expectDisk(*b, mode == render::RenderMode::Mip);
            EXPECT_EQ(b->image.rgba, images[n++]);
        }
        ::unsetenv("LUCENT_AVAILABLE_MEMORY_MB");
        // And the scalar kernels (64-bit indices throughout).
        params.simd = false;
        auto c = render::renderImage(sceneOf(volume, render::RenderMode::Composite), params);
        ASSERT_TRUE(c) << c.error().message;
        expectDisk(*c, false);
    }

    // An axial section through the centre: the ball's disk of radius kRadius, in 1 mm pixels.
    auto plane = mpr::Plane::standard(mpr::Orientation::Axial, kCentre);
    mpr::ResliceOptions ro;
    ro.width = ro.height = 120;
    ro.pixelSpacingMm = 1;
    auto slice = mpr::reslice(*volume, plane, ro);
    ASSERT_TRUE(slice) << slice.error().message;
    int hits = 0;
    for (int y = 0; y < slice->height; ++y) {
        for (int x = 0; x < slice->width; ++x) {
            const Vec3d p = slice->geometry.originMm + slice->geometry.u * double(x) +
                            slice->geometry.v * double(y);
            const double d = length(p - kCentre);
            if (d < kRadius - 1.5) {
                EXPECT_EQ(slice->at(x, y), 1000.0f) << x << "," << y;
                ++hits;
            } else if (d > kRadius + 1.5 && slice->inside(x, y)) {
                EXPECT_EQ(slice->at(x, y), -1000.0f) << x << "," << y;
            }
        }
    }
    EXPECT_GT(hits, 500);

    // The isosurface at 0 HU: every vertex within a voxel of the sphere, all around it.
    surface::IsosurfaceOptions so;
    so.iso = 0;
    auto mesh = surface::extractIsosurface(*volume, so);
    ASSERT_TRUE(mesh) << mesh.error().message;
    ASSERT_GT(mesh->vertexCount(), 2000u);
    Vec3d mean{0, 0, 0};
    for (const auto& p : mesh->positions) {
        const Vec3d q{p.x, p.y, p.z};
        ASSERT_NEAR(length(q - kCentre), kRadius, 1.0) << q.x << "," << q.y << "," << q.z;
        mean = mean + q;
    }
    mean = mean * (1.0 / double(mesh->vertexCount()));
    EXPECT_NEAR(length(mean - kCentre), 0, 0.1);
}

}  // namespace
}  // namespace lucent
