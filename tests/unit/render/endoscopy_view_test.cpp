// Virtual endoscopy in the renderer: a perspective eye inside a synthetic air tube (tissue at
// 40 HU, a cylinder of air at -1000 HU closed by tissue at its far end), rendered with the
// ct-endoscopy preset; near clipping and box culling with the eye inside the box, with crops
// and clipping planes; depth cueing.
#include <gtest/gtest.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/transfer/presets.h>

#include <cmath>

#include "render_test_util.h"

namespace lucent::render {
namespace {

constexpr double kRadiusMm = 8;
constexpr double kCapZ = 70;  // the tube ends here; tissue beyond

// 48 x 48 x 96 voxels of 1 mm, centred on x = y = 0, z from 0: the tube runs along z.
std::shared_ptr<const Volume> tube(VoxelType type = VoxelType::Int16) {
    VolumeGeometry g;
    g.dims = {48, 48, 96};
    g.originMm = {-23.5, -23.5, 0};
    auto v = Volume::create(g, type).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k)
        for (std::int64_t j = 0; j < g.dims.y; ++j)
            for (std::int64_t i = 0; i < g.dims.x; ++i) {
                const Vec3d p = w.apply(toDouble(Vec3i{i, j, k}));
                const bool air = std::hypot(p.x, p.y) < kRadiusMm && p.z < kCapZ;
                v.setValue(i, j, k, air ? -1000 : 40);
            }
    return std::make_shared<const Volume>(std::move(v));
}

RenderOptions endoscopyOptions(const Vec3d& eye, const Vec3d& lookAt) {
    RenderOptions o;
    o.preset = "ct-endoscopy";
    o.width = o.height = 96;
    o.camera = cameraLookingAt(eye, lookAt, Vec3d{0, -1, 0}, 90).value();
    return o;
}

RenderResult renderWith(std::shared_ptr<const Volume> volume, const RenderOptions& o) {
    auto setup = buildScene(std::move(volume), o);
    EXPECT_TRUE(setup) << setup.error().describe();
    auto result = renderImage(setup->scene, setup->params);
    EXPECT_TRUE(result) << result.error().describe();
    return std::move(*result);
}

double luminance(const Image& img, int x, int y) {
    const auto p = img.pixel(x, y);
    return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
}

// Mean luminance and the smallest opacity over a square of pixels.
struct Region {
    double meanLuminance = 0, minOpacity = 1;
};
Region region(const RenderResult& r, int x0, int y0, int size) {
    Region out;
    for (int y = y0; y < y0 + size; ++y)
        for (int x = x0; x < x0 + size; ++x) {
            out.meanLuminance += luminance(r.image, x, y);
            const float a = r.values[std::size_t(y) * std::size_t(r.image.width) + std::size_t(x)];
            out.minOpacity = std::min(out.minOpacity, std::isnan(a) ? 0.0 : double(a));
        }
    out.meanLuminance /= size * size;
    return out;
}

TEST(EndoscopyView, InsideTheTubeTheWallIsOnAllSidesAndTheFarEndInTheCentre) {
    const auto r = renderWith(tube(), endoscopyOptions({0, 0, 10}, {0, 0, 40}));
    const int n = r.image.width, s = 12;
    const Region centre = region(r, n / 2 - s / 2, n / 2 - s / 2, s);
    const Region borders[4] = {region(r, n / 2 - s / 2, 0, s), region(r, n / 2 - s / 2, n - s, s),
                               region(r, 0, n / 2 - s / 2, s), region(r, n - s, n / 2 - s / 2, s)};
    for (const Region& b : borders) {
        EXPECT_GT(b.minOpacity, 0.98);                           // the wall, opaque
        EXPECT_GT(b.meanLuminance, 60.0);                        // and lit
        EXPECT_GT(b.meanLuminance, centre.meanLuminance * 1.5);  // nearer than the far end
    }
    EXPECT_GT(centre.minOpacity, 0.98);  // the closed far end, 60 mm away
    EXPECT_GT(centre.meanLuminance, 5.0);
}

TEST(EndoscopyView, DepthCueingDarkensTheFarEndMoreThanTheNearWall) {
    RenderOptions o = endoscopyOptions({0, 0, 10}, {0, 0, 40});
    const auto cued = renderWith(tube(), o);
    o.appearance = transfer::loadPreset("ct-endoscopy").value();
    o.appearance->depthCueMm = 0;
    const auto plain = renderWith(tube(), o);
    const int n = cued.image.width, s = 12;
    const double centreRatio = region(cued, n / 2 - s / 2, n / 2 - s / 2, s).meanLuminance /
                               region(plain, n / 2 - s / 2, n / 2 - s / 2, s).meanLuminance;
    const double borderRatio = region(cued, 0, n / 2 - s / 2, s).meanLuminance /
                               region(plain, 0, n / 2 - s / 2, s).meanLuminance;
    EXPECT_LT(centreRatio, 0.75);
    EXPECT_GT(borderRatio, centreRatio + 0.1);
}

TEST(EndoscopyView, OneThreadEqualsManyAndTheScalarKernelsAgree) {
    // The depth-cued view from inside, as every render feature: the same bytes for any thread
    // count, and the scalar kernels (the SIMD ones' oracle) within float rounding.
    auto setup = buildScene(tube(), endoscopyOptions({0, 0, 10}, {0, 0, 40})).value();
    RenderParams params = setup.params;
    params.threads = 1;
    const auto one = renderImage(setup.scene, params).value();
    params.threads = 4;
    const auto many = renderImage(setup.scene, params).value();
    EXPECT_EQ(one.image.rgba, many.image.rgba);
    params.simd = false;
    const auto scalar = renderImage(setup.scene, params).value();
    int maxDiff = 0;
    for (std::size_t i = 0; i < one.image.rgba.size(); ++i)
        maxDiff = std::max(maxDiff, std::abs(int(one.image.rgba[i]) - int(scalar.image.rgba[i])));
    EXPECT_LE(maxDiff, 2);
}

TEST(EndoscopyView, ACropBehindTheEyeChangesNothing) {
    // Every ray of a 90 degree view along +z moves forward: what lies behind the eye is never
    // sampled, so cropping it away (the eye stays inside the box) gives the same bytes.
    RenderOptions o = endoscopyOptions({0, 0, 10}, {0, 0, 40});
    const auto full = renderWith(tube(), o);
    o.crop = CropBox{{0, 0, 8}, {47, 47, 95}};
    const auto cropped = renderWith(tube(), o);
    EXPECT_EQ(full.image.rgba, cropped.image.rgba);
}

TEST(EndoscopyView, ACropInFrontOfTheEyeCutsLikeTheSameClipPlane) {
    // The eye outside the cropped box (but inside the volume): rays start where they enter
    // the crop, z = 29.5, exactly as with a clip plane there; the near wall is gone, so the
    // view's border shows the cut face instead of the wall beside the eye.
    RenderOptions o = endoscopyOptions({0, 0, 10}, {0, 0, 40});
    const auto full = renderWith(tube(), o);
    o.crop = CropBox{{0, 0, 30}, {47, 47, 95}};
    const auto cropped = renderWith(tube(), o);
    o.crop.reset();
    o.clipPlanes = {ClipPlane{{0, 0, 29.5}, {0, 0, 1}}};
    const auto clipped = renderWith(tube(), o);
    ASSERT_EQ(cropped.image.rgba.size(), clipped.image.rgba.size());
    int maxDiff = 0;
    for (std::size_t i = 0; i < cropped.image.rgba.size(); ++i)
        maxDiff =
            std::max(maxDiff, std::abs(int(cropped.image.rgba[i]) - int(clipped.image.rgba[i])));
    EXPECT_LE(maxDiff, 2);
    EXPECT_NE(full.image.rgba, cropped.image.rgba);
    // The centre still looks down the tube at the far end; the corners now miss the cut
    // volume's sides or meet its front face farther away than the wall was: darker.
    const int n = full.image.width, s = 8;
    EXPECT_LT(region(cropped, 0, 0, s).meanLuminance, region(full, 0, 0, s).meanLuminance);
    EXPECT_GT(region(cropped, n / 2 - s / 2, n / 2 - s / 2, s).minOpacity, 0.98);
}

TEST(EndoscopyView, AClipPlaneBehindTheEyeChangesNothingAndOneThroughItCutsTheView) {
    RenderOptions o = endoscopyOptions({0, 0, 10}, {0, 0, 40});
    const auto full = renderWith(tube(), o);
    o.clipPlanes = {ClipPlane{{0, 0, 5}, {0, 0, 1}}};
    EXPECT_EQ(renderWith(tube(), o).image.rgba, full.image.rgba);
    // Keeping only x >= 0 (the plane through the eye): the left half of the image (the
    // patient's right, -x, with up = -y) loses its wall and looks out of the tube's cut side.
    o.clipPlanes = {ClipPlane{{0, 0, 0}, {1, 0, 0}}};
    const auto half = renderWith(tube(), o);
    const int n = full.image.width, s = 10;
    EXPECT_EQ(region(half, n - s, n / 2 - s / 2, s).meanLuminance,
              region(full, n - s, n / 2 - s / 2, s).meanLuminance);
    EXPECT_NE(region(half, 0, n / 2 - s / 2, s).meanLuminance,
              region(full, 0, n / 2 - s / 2, s).meanLuminance);
}

TEST(EndoscopyView, AnEyeOutsideTheVolumeIsAnOrdinaryPerspectiveView) {
    // In front of the tube's open... (closed) box face: rays that miss the box are background,
    // the box face itself (tissue, with the tube's mouth) opaque.
    const auto r = renderWith(tube(), endoscopyOptions({0, 0, -60}, {0, 0, 0}));
    const int n = r.image.width;
    EXPECT_TRUE(std::isnan(r.values[0]));  // a corner misses the box
    const auto corner = r.image.pixel(0, 0);
    EXPECT_EQ(corner[0], 0);
    EXPECT_EQ(corner[3], 255);
    // A pixel on the box face beside the tube's mouth: opaque tissue.
    const int x = n / 2 + n / 8;
    EXPECT_GT(r.values[std::size_t(n / 2) * std::size_t(n) + std::size_t(x)], 0.98f);
}

}  // namespace
}  // namespace lucent::render
