#include <gtest/gtest.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/volume/phantom.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "render_test_util.h"

namespace lucent::render {
namespace {

using testutil::axisCamera;
using testutil::makeVolume;
using testutil::psnr;

transfer::Appearance constantAppearance(double alpha) {
    transfer::Appearance a;
    a.scalarOpacity = transfer::PiecewiseFunction({{0, alpha}, {1000, alpha}});
    a.color.addPoint(0, 1, 1, 1);
    a.shading.enabled = false;
    a.referenceStepMm = 1.0;
    return a;
}

// A deterministic pseudo-random volume (LCG), unit spacing.
std::shared_ptr<const Volume> randomVolume(Vec3i dims, std::uint32_t seed) {
    VolumeGeometry g;
    g.dims = dims;
    auto v = Volume::create(g, VoxelType::Int16).value();
    std::uint32_t s = seed;
    for (auto& x : v.voxels<std::int16_t>()) {
        s = s * 1664525u + 1013904223u;
        x = static_cast<std::int16_t>(int(s >> 20) - 2048);
    }
    return std::make_shared<const Volume>(std::move(v));
}

std::shared_ptr<const Volume> smallHead() {
    HeadPhantomOptions o;
    o.dims = {64, 76, 64};
    o.spacingMm = {3.0, 3.0, 3.0};
    return std::make_shared<const Volume>(makeHeadPhantom(o).value());
}

// A square render of a preset and mode from an orbit position ("" mode: the preset's).
RenderOptions viewOptions(const std::string& preset,
                          const std::string& mode,
                          int size,
                          double azimuth,
                          double elevation) {
    RenderOptions o;
    o.preset = preset;
    o.mode = renderModeFromString(mode);
    o.width = o.height = size;
    o.azimuthDeg = azimuth;
    o.elevationDeg = elevation;
    return o;
}

SceneSetup headSetup(const std::string& preset, int size, const std::string& mode = "") {
    RenderOptions o;
    o.preset = preset;
    o.mode = renderModeFromString(mode);
    o.width = o.height = size;
    return buildScene(smallHead(), o).value();
}

TEST(Composite, ConstantSlabGivesOneMinusOneMinusAlphaToTheN) {
    VolumeGeometry g;
    g.dims = {6, 6, 20};
    g.spacingMm = {1, 1, 0.5};  // 10 mm thick along z
    Scene s;
    s.volume = makeVolume(g, [](const Vec3d&) { return 100.0; });
    const double a = 0.3;
    s.appearance = constantAppearance(a);
    s.camera = axisCamera(*s.volume);
    s.quality.jitter = false;
    s.quality.earlyTerminationOpacity = 1.0;
    for (double step : {0.25, 0.5, 1.0, 2.5}) {
        s.quality.sampleDistanceMm = step;
        RenderParams p;
        p.width = p.height = 6;
        auto r = renderImage(s, p);
        ASSERT_TRUE(r) << r.error().describe();
        const double expected = 1 - std::pow(1 - a, 10.0 / 1.0);  // n = 10 reference steps
        EXPECT_NEAR(r->values[3 * 6 + 3], expected, 2e-4) << "step " << step;
        // The per-step form: n = 10/step samples of alpha' = 1-(1-a)^step.
        const double perStep = 1 - std::pow(1 - a, step);
        EXPECT_NEAR(r->values[3 * 6 + 3], 1 - std::pow(1 - perStep, 10.0 / step), 2e-4);
    }
}

TEST(Projection, ParallelMipMinIpAverageEqualBruteForceAlongAnAxis) {
    const Vec3i d{24, 20, 16};
    Scene s;
    s.volume = randomVolume(d, 7);
    s.appearance = constantAppearance(0.5);
    s.camera = axisCamera(*s.volume);
    s.quality.jitter = false;
    s.quality.sampleDistanceMm = 1.0;  // samples land on voxel centres
    RenderParams p;
    p.width = int(d.x);
    p.height = int(d.y);
    for (RenderMode mode : {RenderMode::Mip, RenderMode::MinIp, RenderMode::Average}) {
        s.mode = mode;
        auto r = renderImage(s, p);
        ASSERT_TRUE(r) << r.error().describe();
        for (std::int64_t j = 0; j < d.y; ++j) {
            for (std::int64_t i = 0; i < d.x; ++i) {
                double mx = -1e9, mn = 1e9, sum = 0;
                for (std::int64_t k = 0; k < d.z; ++k) {
                    const double v = s.volume->value(i, j, k);
                    mx = std::max(mx, v);
                    mn = std::min(mn, v);
                    sum += v;
                }
                const double expected = mode == RenderMode::Mip     ? mx
                                        : mode == RenderMode::MinIp ? mn
                                                                    : sum / double(d.z);
                ASSERT_NEAR(r->values[std::size_t(j * d.x + i)], expected, 1e-3)
                    << toString(mode) << " at " << i << "," << j;
            }
        }
    }
    // Nearest interpolation at the default (half-voxel) step gives the same maximum.
    s.mode = RenderMode::Mip;
    s.quality.sampleDistanceMm = 0;
    s.quality.interpolation = Interpolation::Nearest;
    auto r = renderImage(s, p);
    ASSERT_TRUE(r);
    for (std::int64_t i = 0; i < d.x; ++i) {
        double mx = -1e9;
        for (std::int64_t k = 0; k < d.z; ++k) mx = std::max(mx, s.volume->value(i, 5, k));
        EXPECT_EQ(r->values[std::size_t(5 * d.x + i)], float(mx));
    }
}

TEST(Isosurface, SphereSilhouetteRadiusWithinHalfAPixel) {
    VolumeGeometry g;
    g.dims = {64, 64, 64};
    g.originMm = {-31.5, -31.5, -31.5};
    const double radiusMm = 20.3;
    Scene s;
    s.volume = makeVolume(g, [&](const Vec3d& p) { return 100.0 * (radiusMm - length(p)); });
    s.appearance = constantAppearance(0.5);
    s.mode = RenderMode::Isosurface;
    s.isosurfaces = {{0.0, {1, 1, 1}, 1.0}};
    s.camera = axisCamera(*s.volume);
    s.camera.parallelScale = 32;  // 128 px over 64 mm: 0.5 mm per pixel
    RenderParams p;
    p.width = p.height = 128;
    auto r = renderImage(s, p);
    ASSERT_TRUE(r) << r.error().describe();
    double covered = 0;
    for (float a : r->values) covered += (a == a && a > 0.5f) ? 1 : 0;
    const double radiusPx = std::sqrt(covered / std::numbers::pi);
    EXPECT_NEAR(radiusPx, radiusMm / 0.5, 0.5);
}

TEST(Isosurface, TranslucentOuterSurfaceShowsTheInnerOne) {
    VolumeGeometry g;
    g.dims = {48, 48, 48};
    g.originMm = {-23.5, -23.5, -23.5};
    Scene s;
    s.volume = makeVolume(g, [&](const Vec3d& p) { return 100.0 * (20 - length(p)); });
    s.appearance = constantAppearance(0.5);
    s.appearance.shading.enabled = false;
    s.mode = RenderMode::Isosurface;
    // Outer shell (value 0, r = 20) red at 0.5; inner (value 1000, r = 10) green, opaque.
    s.isosurfaces = {{0.0, {1, 0, 0}, 0.5}, {1000.0, {0, 1, 0}, 1.0}};
    s.camera = axisCamera(*s.volume);
    RenderParams p;
    p.width = p.height = 48;
    auto r = renderImage(s, p);
    ASSERT_TRUE(r);
    const auto centre = r->image.pixel(24, 24);    // through both surfaces
    const auto rim = r->image.pixel(24, 24 + 15);  // outer only
    EXPECT_GT(centre[1], 150);                     // green shows through the red shell
    EXPECT_GT(centre[0], 150);
    EXPECT_NEAR(r->values[24 * 48 + 24], 1.0, 1e-6);
    EXPECT_LT(rim[1], 10);
    // The rim ray enters and leaves the outer shell: two crossings at 0.5 each.
    EXPECT_NEAR(r->values[(24 + 15) * 48 + 24], 0.75, 1e-6);
}

TEST(Geometry, PermutedFlippedDirectionRendersLikeTheAxisAlignedVolume) {
    HeadPhantomOptions o;
    o.dims = {40, 48, 36};
    o.spacingMm = {4.0, 3.5, 4.5};
    const Volume a = makeHeadPhantom(o).value();
    const Vec3i da = a.dims();
    // B: i' = k, j' = (nx-1-i), k' = j, with the direction matrix saying so.
    VolumeGeometry gb;
    gb.dims = {da.z, da.x, da.y};
    gb.spacingMm = {a.spacingMm().z, a.spacingMm().x, a.spacingMm().y};
    gb.direction = Mat3::fromColumns({0, 0, 1}, {-1, 0, 0}, {0, 1, 0});
    gb.originMm = a.worldFromIndex().apply({double(da.x - 1), 0, 0});
    Volume b = Volume::create(gb, VoxelType::Int16).value();
    for (std::int64_t k = 0; k < gb.dims.z; ++k) {
        for (std::int64_t j = 0; j < gb.dims.y; ++j) {
            for (std::int64_t i = 0; i < gb.dims.x; ++i)
                b.setValue(i, j, k, a.value(da.x - 1 - j, k, i));
        }
    }
    b.info() = a.info();
    RenderOptions opt;
    opt.preset = "ct-skin-bone";
    opt.width = opt.height = 96;
    opt.azimuthDeg = 30;
    opt.elevationDeg = 20;
    auto sa = buildScene(std::make_shared<const Volume>(a), opt).value();
    auto sb = buildScene(std::make_shared<const Volume>(std::move(b)), opt).value();
    auto ra = renderImage(sa.scene, sa.params).value();
    auto rb = renderImage(sb.scene, sb.params).value();
    const double db = psnr(ra.image, rb.image);
    std::printf("axis-aligned vs permuted/flipped direction: PSNR %.1f dB\n", db);
    EXPECT_GT(db, 45.0);
}

TEST(Quality, HalfTheSampleDistanceAgreesToFortyDecibels) {
    auto setup = headSetup("ct-skin-bone", 128);
    auto coarse = renderImage(setup.scene, setup.params).value();
    setup.scene.quality.sampleDistanceMm =
        0.5 * effectiveSampleDistanceMm(setup.scene, setup.params);
    auto fine = renderImage(setup.scene, setup.params).value();
    const double db = psnr(coarse.image, fine.image);
    std::printf("default vs half sample distance: PSNR %.1f dB\n", db);
    EXPECT_GE(db, 40.0);
}

TEST(Quality, DefaultAgainstReferenceOnTheHeadPhantom) {
    auto setup = headSetup("ct-skin-bone", 128);
    auto normal = renderImage(setup.scene, setup.params).value();
    setup.params.reference = true;
    auto reference = renderImage(setup.scene, setup.params).value();
    const double db = psnr(normal.image, reference.image);
    std::printf("default vs reference: PSNR %.1f dB\n", db);
    EXPECT_GE(db, 38.0);
}

TEST(Determinism, OneThreadAndManyThreadsAreByteIdentical) {
    for (const char* mode : {"composite", "mip", "isosurface"}) {
        auto setup = headSetup("ct-skin-bone", 96, mode);
        setup.params.threads = 1;
        auto one = renderImage(setup.scene, setup.params).value();
        setup.params.threads = 4;
        setup.params.tileSize = 8;
        auto many = renderImage(setup.scene, setup.params).value();
        EXPECT_EQ(one.image.rgba, many.image.rgba) << mode;
    }
}

// One Renderer across frames keeps what it derived from the appearance (lookup table,
// skipping masks) only while that stays the same: after each change of preset, shift, mode,
// sample distance or volume its image equals a fresh renderImage of the new scene.
TEST(Renderer, FollowsEveryChangeOfWhatItKeepsAcrossFrames) {
    auto head = smallHead();
    auto other = randomVolume({40, 36, 30}, 7);
    struct Step {
        std::shared_ptr<const Volume> volume;
        const char* preset;
        const char* mode;
        double shift, sampleDistance, azimuth;
    };
    const Step steps[] = {{head, "ct-bone", "", 0, 0, 0},
                          {head, "ct-bone", "", 0, 0, 40},
                          {head, "ct-skin-bone", "", 0, 0, 40},
                          {head, "ct-skin-bone", "", 300, 0, 40},
                          {head, "ct-skin-bone", "mip", 300, 0, 40},
                          {head, "ct-skin-bone", "", 300, 1.2, 40},
                          {other, "ct-bone", "", 0, 0, 40},
                          {head, "ct-bone", "", 0, 0, 0}};
    Renderer renderer;
    for (const Step& step : steps) {
        RenderOptions ro = viewOptions(step.preset, step.mode, 64, step.azimuth, 15);
        ro.shiftHu = step.shift;
        ro.sampleDistanceMm = step.sampleDistance;
        auto setup = buildScene(step.volume, ro).value();
        const auto kept = renderer.render(setup.scene, setup.params).value();
        const auto fresh = renderImage(setup.scene, setup.params).value();
        EXPECT_EQ(kept.image.rgba, fresh.image.rgba)
            << step.preset << " " << step.mode << " shift " << step.shift << " step "
            << step.sampleDistance;
    }
}

// Also on a volume with thick slices, whose bricks are shorter along z (8 x 8 x 2 voxels here)
// and seen from an oblique direction, where rays cross brick faces of every axis.
TEST(EmptySpaceSkipping, DoesNotChangeTheImage) {
    HeadPhantomOptions thick;
    thick.dims = {64, 76, 22};
    thick.spacingMm = {3.0, 3.0, 9.0};
    const auto thickHead = std::make_shared<const Volume>(makeHeadPhantom(thick).value());
    for (const auto& volume : {smallHead(), thickHead}) {
        for (const char* mode : {"composite", "mip", "minip", "isosurface"}) {
            auto setup = buildScene(volume, viewOptions("ct-bone", mode, 96, 35, 40)).value();
            auto skipped = renderImage(setup.scene, setup.params).value();
            setup.scene.quality.emptySpaceSkipping = false;
            auto full = renderImage(setup.scene, setup.params).value();
            EXPECT_EQ(skipped.image.rgba, full.image.rgba)
                << mode << " dims z " << volume->dims().z;
            if (std::string(mode) == "composite") {
                EXPECT_LT(skipped.stats.samples, full.stats.samples / 2)
                    << " dims z " << volume->dims().z;
            }
        }
    }
}

// Mean image position of the pixels whose MIP value is near `hu`.
std::optional<std::pair<double, double>> findValue(const RenderResult& r, double hu) {
    double sx = 0, sy = 0, n = 0;
    for (int y = 0; y < r.image.height; ++y) {
        for (int x = 0; x < r.image.width; ++x) {
            const float v = r.values[std::size_t(y * r.image.width + x)];
            if (std::abs(v - hu) < 50) {
                sx += x;
                sy += y;
                ++n;
            }
        }
    }
    if (n == 0)
        return std::nullopt;
    return std::pair{sx / n, sy / n};
}

TEST(Orientation, StandardViewsPutThePhantomMarkersWhereAPersonWouldSeeThem) {
    RenderOptions o;
    o.preset = "ct-mip";
    o.width = o.height = 128;
    o.parallel = true;
    auto volume = smallHead();
    auto render = [&](const char* view) {
        o.view = standardViewFromString(view).value();
        auto s = buildScene(volume, o).value();
        return renderImage(s.scene, s.params).value();
    };
    const double half = 64;
    auto anterior = render("anterior");
    auto left = findValue(anterior, kPhantomLeftMarkerHu);
    ASSERT_TRUE(left);
    EXPECT_GT(left->first, half + 20) << "anterior view: patient left must be on the image right";
    auto top = findValue(anterior, kPhantomSuperiorMarkerHu);
    ASSERT_TRUE(top);
    EXPECT_LT(top->second, half - 20) << "superior must be up";
    auto posterior = render("posterior");
    EXPECT_LT(findValue(posterior, kPhantomLeftMarkerHu)->first, half - 20);
    auto superior = render("superior");
    EXPECT_LT(findValue(superior, kPhantomAnteriorMarkerHu)->second, half - 20)
        << "anterior up in superior view";
    EXPECT_LT(findValue(superior, kPhantomLeftMarkerHu)->first, half - 20)
        << "from above, left is on the left";
    auto leftView = render("left");
    EXPECT_LT(findValue(leftView, kPhantomAnteriorMarkerHu)->first, half - 20)
        << "left view: nose to the left";
    // Azimuth 90 from anterior is the left view.
    o.azimuthDeg = 90;
    auto turned = render("anterior");
    EXPECT_EQ(turned.image.rgba, leftView.image.rgba);
}

// Pixels whose rays cannot meet the volume's box are not traced (the renderer bounds the box's
// projection): against an analytic slab test of every pixel's ray, every pixel whose ray
// clearly crosses a tilted box is a hit and every one that clearly misses it is not, with the
// box small in the image, larger than the image, and around the camera.
TEST(Culling, EveryPixelWhoseRayMeetsTheBoxIsTraced) {
    VolumeGeometry g;
    g.dims = {12, 9, 7};
    g.spacingMm = {2.0, 3.0, 2.5};
    const double c = std::cos(0.4), sn = std::sin(0.4);
    g.direction = Mat3::fromColumns({c, sn, 0}, {-sn, c, 0}, {0, 0, 1});
    Scene s;
    s.volume = makeVolume(g, [](const Vec3d&) { return 100.0; });
    s.appearance = constantAppearance(0.5);
    const Affine3 indexFromWorld = s.volume->indexFromWorld();
    const Vec3d lo{-0.5, -0.5, -0.5}, hi = toDouble(g.dims) - Vec3d{0.5, 0.5, 0.5};
    // The ray's chord through the box grown (grow > 0) or shrunk by `grow` voxels.
    auto chord = [&](const Ray& ray, double grow) {
        const Vec3d o = indexFromWorld.apply(ray.origin),
                    d = indexFromWorld.applyToVector(ray.direction);
        double t0 = 0, t1 = std::numeric_limits<double>::infinity();
        for (int a = 0; a < 3; ++a) {
            const double l = lo[a] - grow, h = hi[a] + grow;
            if (std::abs(d[a]) < 1e-15) {
                if (o[a] < l || o[a] > h)
                    return -1.0;
                continue;
            }
            double ta = (l - o[a]) / d[a], tb = (h - o[a]) / d[a];
            if (ta > tb)
                std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
        }
        return t1 - t0;
    };
    struct View {
        double azimuth, elevation, zoom, dolly;
    };
    for (const View view :
         {View{30, 20, 0.3, 1}, View{-50, -35, 0.5, 1}, View{10, 5, 3.0, 1}, View{0, 0, 1, 12}}) {
        CameraSpec spec;
        spec.azimuthDeg = view.azimuth;
        spec.elevationDeg = view.elevation;
        spec.zoom = view.zoom;
        spec.dolly = view.dolly;
        s.camera = makeCamera(s.volume->geometry().worldBounds(), spec, 1.0);
        RenderParams p;
        p.width = p.height = 64;
        const auto r = renderImage(s, p).value();
        int hits = 0, checked = 0;
        for (int y = 0; y < p.height; ++y) {
            for (int x = 0; x < p.width; ++x) {
                const Ray ray = s.camera.generateRay(2.0 * (x + 0.5) / p.width - 1.0,
                                                     1.0 - 2.0 * (y + 0.5) / p.height, 1.0);
                const bool traced = !std::isnan(r.values[std::size_t(y * p.width + x)]);
                if (chord(ray, -1e-3) > 1e-3) {
                    EXPECT_TRUE(traced) << "pixel " << x << "," << y << " azimuth " << view.azimuth;
                    ++hits;
                    ++checked;
                } else if (chord(ray, 1e-3) < 0) {
                    EXPECT_FALSE(traced)
                        << "pixel " << x << "," << y << " azimuth " << view.azimuth;
                    ++checked;
                }
            }
        }
        EXPECT_GT(hits, 0) << "azimuth " << view.azimuth;
        EXPECT_GT(checked, p.width * p.height * 9 / 10) << "azimuth " << view.azimuth;
    }
}

TEST(Crop, RemovesTheCroppedSide) {
    RenderOptions o;
    o.preset = "ct-mip";
    o.width = o.height = 64;
    auto volume = smallHead();
    auto s = buildScene(volume, o).value();
    ASSERT_TRUE(findValue(renderImage(s.scene, s.params).value(), kPhantomLeftMarkerHu));
    // Keep only the right half (low i = patient right): the left marker disappears.
    s.scene.crop =
        CropBox{{0, 0, 0}, {volume->dims().x / 2, volume->dims().y - 1, volume->dims().z - 1}};
    EXPECT_FALSE(findValue(renderImage(s.scene, s.params).value(), kPhantomLeftMarkerHu));
    // The same with a clipping plane at x = 0 keeping -x.
    s.scene.crop.reset();
    s.scene.clipPlanes = {{{0, 0, 0}, {-1, 0, 0}}};
    EXPECT_FALSE(findValue(renderImage(s.scene, s.params).value(), kPhantomLeftMarkerHu));
}

TEST(Output, TransparentBackgroundHasStraightAlpha) {
    VolumeGeometry g;
    g.dims = {6, 6, 10};
    Scene s;
    s.volume = makeVolume(g, [](const Vec3d&) { return 100.0; });
    s.appearance = constantAppearance(0.1);
    s.appearance.color = {};
    s.appearance.color.addPoint(0, 1, 0.5, 0);
    s.camera = axisCamera(*s.volume);
    s.quality.jitter = false;
    s.transparentBackground = true;
    RenderParams p;
    p.width = p.height = 6;
    auto r = renderImage(s, p).value();
    const auto px = r.image.pixel(3, 3);
    // Straight alpha: the colour is the TF colour itself, whatever the opacity.
    EXPECT_EQ(px[0], 255);
    EXPECT_NEAR(px[1], 128, 1);
    EXPECT_EQ(px[2], 0);
    EXPECT_NEAR(px[3], std::lround(255 * (1 - std::pow(0.9, 10))), 1);
    // Outside the volume: fully transparent.
    s.camera.parallelScale *= 4;
    auto wide = renderImage(s, p).value();
    EXPECT_EQ(wide.image.pixel(0, 0)[3], 0);
}

TEST(Progressive, CoarsePassAndCancellation) {
    auto setup = headSetup("ct-skin-bone", 128);
    setup.params.downscale = 4;
    setup.params.stepScale = 2;
    auto coarse = renderImage(setup.scene, setup.params).value();
    EXPECT_EQ(coarse.image.width, 128);
    EXPECT_EQ(coarse.stats.rays, 32 * 32);
    int calls = 0;
    setup.params.downscale = 1;
    auto cancelled =
        renderImage(setup.scene, setup.params, [&](double) { return ++calls < 3; }).value();
    EXPECT_TRUE(cancelled.cancelled);
    EXPECT_LT(calls, 64);
}

TEST(Options, ErrorsAreUsageErrors) {
    auto volume = smallHead();
    RenderOptions o;
    o.preset = "nope";
    auto r = buildScene(volume, o);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(r.error().message.find("ct-bone"), std::string::npos);
    o = {};
    o.zoom = -1;
    EXPECT_EQ(buildScene(volume, o).error().code, ErrorCode::InvalidArgument);
    EXPECT_FALSE(renderModeFromString("xray"));
}

}  // namespace
}  // namespace lucent::render

namespace lucent::render {
namespace {

// The SIMD kernels against the scalar oracle (RenderParams::simd = false) on 16-bit volumes
// (int16 head phantom, and the same values shifted into uint16): the images must agree. The
// composite filter only drops samples the scalar kernel finds invisible; the SIMD shader
// classifies and shades the others with float rounding of its own, so images agree to a
// level or two (PSNR >= 50 dB); skipping stays exact with the SIMD path, and so does the
// Renderer's bricked copy of the voxels (the same voxels, read from another place).
TEST(Simd, KernelsMatchTheScalarOracle) {
    HeadPhantomOptions o;
    o.dims = {70, 80, 60};
    o.spacingMm = {2.7, 2.7, 3.1};
    auto head = std::make_shared<const Volume>(makeHeadPhantom(o).value());
    auto u16 = Volume::create(head->geometry(), VoxelType::UInt16).value();
    {
        auto src = head->voxels<std::int16_t>();
        auto dst = u16.voxels<std::uint16_t>();
        for (std::size_t i = 0; i < src.size(); ++i)
            dst[i] = static_cast<std::uint16_t>(int(src[i]) + 1024);
    }
    auto unsignedHead = std::make_shared<const Volume>(std::move(u16));
    for (const auto& [volume, shift] : {std::pair{head, 0.0}, std::pair{unsignedHead, 1024.0}}) {
        for (const char* preset : {"ct-bone", "ct-skin-bone"}) {
            for (double az : {0.0, 37.0, 90.0}) {
                RenderOptions ro = viewOptions(preset, "", 80, az, 20);
                ro.shiftHu = shift;
                auto setup = buildScene(volume, ro).value();
                auto fast = renderImage(setup.scene, setup.params).value();
                Renderer renderer;
                EXPECT_EQ(renderer.render(setup.scene, setup.params).value().image.rgba,
                          fast.image.rgba)
                    << preset << " azimuth " << az << " shift " << shift << ": bricked voxels";
                setup.params.simd = false;
                auto scalar = renderImage(setup.scene, setup.params).value();
                ASSERT_EQ(fast.image.rgba.size(), scalar.image.rgba.size());
                int worst = 0;
                for (std::size_t i = 0; i < fast.image.rgba.size(); ++i) {
                    worst = std::max(worst,
                                     std::abs(int(fast.image.rgba[i]) - int(scalar.image.rgba[i])));
                }
                EXPECT_LE(worst, 2) << preset << " azimuth " << az << " shift " << shift;
                EXPECT_GE(psnr(fast.image, scalar.image), 50.0)
                    << preset << " azimuth " << az << " shift " << shift;
                setup.scene.quality.emptySpaceSkipping = false;
                setup.params.simd = true;
                auto unskipped = renderImage(setup.scene, setup.params).value();
                EXPECT_EQ(fast.image.rgba, unskipped.image.rgba) << preset << " azimuth " << az;
            }
        }
    }
}

// MIP and MinIP take their values from the SIMD trilinear: equal to the scalar values up to
// float rounding (under 1e-5 of the value range: the portable kernels round the sample position
// and each lerp's product where the SIMD ones fuse them), so the projected values agree to
// that and the images to one grey level at most; skipping on and off and the Renderer's bricked
// voxels stay byte-identical.
TEST(Simd, ProjectionValuesMatchTheScalarOracle) {
    HeadPhantomOptions o;
    o.dims = {70, 80, 60};
    o.spacingMm = {2.7, 2.7, 3.1};
    auto head = std::make_shared<const Volume>(makeHeadPhantom(o).value());
    const ValueRange range = head->range();
    for (const char* mode : {"mip", "minip"}) {
        for (double az : {0.0, 37.0}) {
            auto setup = buildScene(head, viewOptions("ct-bone", mode, 80, az, 0)).value();
            auto fast = renderImage(setup.scene, setup.params).value();
            Renderer renderer;
            const auto bricked = renderer.render(setup.scene, setup.params).value();
            EXPECT_EQ(bricked.image.rgba, fast.image.rgba) << mode << ": bricked voxels";
            EXPECT_EQ(std::memcmp(bricked.values.data(), fast.values.data(),
                                  fast.values.size() * sizeof(float)),
                      0)
                << mode << ": bricked voxels";
            setup.params.simd = false;
            auto scalar = renderImage(setup.scene, setup.params).value();
            ASSERT_EQ(fast.values.size(), scalar.values.size());
            double worst = 0;
            for (std::size_t i = 0; i < fast.values.size(); ++i) {
                if (std::isnan(scalar.values[i])) {
                    EXPECT_TRUE(std::isnan(fast.values[i]));
                    continue;
                }
                worst =
                    std::max(worst, std::abs(double(fast.values[i]) - double(scalar.values[i])));
            }
            EXPECT_LE(worst, 1e-5 * (range.max - range.min)) << mode;
            for (std::size_t i = 0; i < fast.image.rgba.size(); ++i) {
                ASSERT_LE(std::abs(int(fast.image.rgba[i]) - int(scalar.image.rgba[i])), 1) << mode;
            }
            setup.params.simd = true;
            setup.scene.quality.emptySpaceSkipping = false;
            auto unskipped = renderImage(setup.scene, setup.params).value();
            EXPECT_EQ(fast.image.rgba, unskipped.image.rgba) << mode;
        }
    }
}

// Small and thin 16-bit volumes (2..9 voxels per axis, random values) put most samples next
// to a border, where the SIMD kernels must fall back or clamp like the scalar oracle: every
// mode agrees with the scalar kernel to two levels, through the one-shot and the cached
// Renderer paths alike.
TEST(Simd, TinyVolumesMatchTheScalarOracle) {
    std::uint32_t seed = 12345;
    auto next = [&] {
        seed = seed * 1664525u + 1013904223u;
        return seed >> 8;
    };
    Renderer renderer;
    for (const Vec3i dims :
         {Vec3i{2, 2, 2}, Vec3i{3, 2, 5}, Vec3i{4, 4, 4}, Vec3i{9, 5, 4}, Vec3i{5, 9, 7}}) {
        VolumeGeometry g;
        g.dims = dims;
        g.spacingMm = {1.0, 0.8, 1.3};
        auto v = Volume::create(g, VoxelType::Int16).value();
        for (auto& x : v.voxels<std::int16_t>())
            x = static_cast<std::int16_t>(int(next() % 2400) - 1000);
        auto volume = std::make_shared<const Volume>(std::move(v));
        for (const char* mode : {"composite", "mip", "minip"}) {
            for (double az : {0.0, 33.0}) {
                auto setup = buildScene(volume, viewOptions("ct-bone", mode, 48, az, 25)).value();
                const auto fast = renderImage(setup.scene, setup.params).value();
                const auto cached = renderer.render(setup.scene, setup.params).value();
                setup.params.simd = false;
                const auto scalar = renderImage(setup.scene, setup.params).value();
                int worst = 0;
                for (std::size_t i = 0; i < fast.image.rgba.size(); ++i) {
                    worst = std::max(worst,
                                     std::abs(int(fast.image.rgba[i]) - int(scalar.image.rgba[i])));
                }
                EXPECT_LE(worst, 2) << mode << " dims " << dims.x << "x" << dims.y << "x" << dims.z;
                EXPECT_EQ(fast.image.rgba, cached.image.rgba) << mode;
            }
        }
    }
}

}  // namespace
}  // namespace lucent::render
