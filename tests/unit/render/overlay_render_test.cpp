// A second volume fused in 3D (Scene::overlay): where it shows, in which colours, and that it
// changes nothing where it does not.
#include <gtest/gtest.h>
#include <lucent/overlay/colormap.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/transfer/appearance.h>
#include <lucent/volume/phantom.h>
#include <support/label_fixtures.h>

#include <cmath>
#include <functional>

namespace lucent::render {
namespace {

HeadPhantomOptions smallPhantom() {
    HeadPhantomOptions o;
    o.dims = {80, 96, 80};
    o.spacingMm = {2.4, 2.4, 2.4};
    return o;
}

std::shared_ptr<const Volume> phantom() {
    static const auto v = std::make_shared<const Volume>(makeHeadPhantom(smallPhantom()).value());
    return v;
}

// Soft tissue faint grey, bone a little denser: the inside of the head shows through.
transfer::Appearance faintHead() {
    transfer::Appearance a;
    a.scalarOpacity =
        transfer::PiecewiseFunction({{-500, 0}, {-100, 0.002}, {300, 0.004}, {2000, 0.03}});
    a.color.addPoint(-500, 0.8, 0.8, 0.8);
    a.color.addPoint(2000, 1, 1, 1);
    a.referenceStepMm = 1.0;
    return a;
}

// f(world position) at the voxel centres of `g` (float32).
std::shared_ptr<const Volume> field(const VolumeGeometry& g,
                                    const std::function<double(const Vec3d&)>& f) {
    Volume v = Volume::create(g, VoxelType::Float32).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k)
        for (std::int64_t j = 0; j < g.dims.y; ++j)
            for (std::int64_t i = 0; i < g.dims.x; ++i)
                v.setValue(i, j, k, f(w.apply({double(i), double(j), double(k)})));
    return std::make_shared<const Volume>(std::move(v));
}

// A Gaussian hot spot (peak 10, sigma 5 mm) at `centre`, in a grid rotated 35 degrees and
// scaled (1.7 x 2.1 x 1.3 mm) against the phantom's.
std::shared_ptr<const Volume> hotSpot(const Vec3d& centre, double peak = 10) {
    const auto g = test::rotatedGrid(centre, 30, {1.7, 2.1, 1.3}, 35);
    return field(g, [&](const Vec3d& p) {
        const double r = length(p - centre);
        return peak * std::exp(-r * r / (2 * 5.0 * 5.0));
    });
}

// Inside the head, off its centre on every axis.
Vec3d spotCentre() {
    return phantom()->geometry().worldBounds().center() + Vec3d{30, 12, -18};
}

SceneSetup setupFor(StandardView view, bool parallel) {
    RenderOptions o;
    o.appearance = faintHead();
    o.width = o.height = 128;
    o.view = view;
    o.parallel = parallel;
    o.threads = 2;
    return buildScene(phantom(), o).value();
}

Image render(const Scene& scene, RenderParams params) {
    auto r = renderImage(scene, params);
    EXPECT_TRUE(r) << r.error().describe();
    return r ? r->image : Image{};
}

// Pixels the overlay colours: clearly more red than blue (the anatomy is grey).
bool coloured(const Image& img, int x, int y) {
    const auto p = img.pixel(x, y);
    return int(p[0]) - int(p[2]) > 40;
}

// Where the camera projects `p` (pixel coordinates, x right, y down).
void projectToPixel(const Camera& camera, int size, const Vec3d& p, double& x, double& y) {
    double u = 0, v = 0;
    ASSERT_TRUE(RayGenerator(camera, 1.0).project(p, u, v));
    x = (u + 1) * 0.5 * size - 0.5;
    y = (1 - v) * 0.5 * size - 0.5;
}

class OverlayHotSpot : public ::testing::TestWithParam<std::tuple<StandardView, bool>> {};

TEST_P(OverlayHotSpot, HotSpotInARotatedScaledGridAppearsAtItsProjectedCentre) {
    const auto [view, parallel] = GetParam();
    const Vec3d centre = spotCentre();
    SceneSetup s = setupFor(view, parallel);
    s.scene.overlay = OverlayVolume{hotSpot(centre), {overlay::Colormap::Hot, 4, 10, 0.8f}};
    const Image img = render(s.scene, s.params);
    double sx = 0, sy = 0;
    int n = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if (coloured(img, x, y)) {
                sx += x;
                sy += y;
                ++n;
            }
    double px = 0, py = 0;
    projectToPixel(s.scene.camera, 128, centre, px, py);
    ASSERT_GT(n, 8);
    EXPECT_NEAR(sx / n, px, parallel ? 1.0 : 1.5);
    EXPECT_NEAR(sy / n, py, parallel ? 1.0 : 1.5);
    // The plain image has no such pixels.
    SceneSetup plain = setupFor(view, parallel);
    const Image base = render(plain.scene, plain.params);
    int before = 0;
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x) before += coloured(base, x, y) ? 1 : 0;
    EXPECT_EQ(before, 0);
}

INSTANTIATE_TEST_SUITE_P(Views,
                         OverlayHotSpot,
                         ::testing::Combine(::testing::Values(StandardView::Anterior,
                                                              StandardView::Left,
                                                              StandardView::Superior),
                                            ::testing::Bool()));

TEST(OverlayRender, OverlayBelowItsThresholdGivesThePlainImageByteForByte) {
    const Vec3d centre = spotCentre();
    for (const bool simd : {true, false}) {
        SceneSetup s = setupFor(StandardView::Anterior, false);
        s.params.simd = simd;
        const Image plain = render(s.scene, s.params);
        s.scene.overlay = OverlayVolume{hotSpot(centre), {overlay::Colormap::Hot, 10.5, 20, 1}};
        EXPECT_EQ(render(s.scene, s.params).rgba, plain.rgba) << "simd " << simd;
    }
}

TEST(OverlayRender, PixelsAwayFromTheHotSpotAreThePlainOnes) {
    // Only the core (above 9 of 10, within 2.3 mm of the centre) is visible: every ray that
    // misses it, inside the overlay's grid or not, keeps the plain pixel exactly (the SIMD
    // kernels' samples included).
    const Vec3d centre = spotCentre();
    SceneSetup s = setupFor(StandardView::Anterior, true);
    const Image plain = render(s.scene, s.params);
    s.scene.overlay = OverlayVolume{hotSpot(centre), {overlay::Colormap::Hot, 9, 10, 1}};
    const Image fused = render(s.scene, s.params);
    double px = 0, py = 0;
    projectToPixel(s.scene.camera, 128, centre, px, py);
    const double pixelMm = 2 * s.scene.camera.parallelScale / 128;
    int changed = 0, far = 0;
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x) {
            const std::size_t i = 4 * (std::size_t(y) * 128 + std::size_t(x));
            const bool same = std::equal(&plain.rgba[i], &plain.rgba[i] + 4, &fused.rgba[i]);
            changed += same ? 0 : 1;
            if (std::hypot(x - px, y - py) * pixelMm > 2.3 + 2 * pixelMm)
                far += same ? 0 : 1;
        }
    EXPECT_GT(changed, 0);
    EXPECT_EQ(far, 0);
}

// A ball of constant value in another grid, seen through empty anatomy (opacity 0): its
// colour is the map's at the value.
TEST(OverlayRender, ColourAtTheHotSpotFollowsTheColourMap) {
    const Vec3d centre = phantom()->geometry().worldBounds().center();
    const auto g = test::rotatedGrid(centre, 40, {1.0, 1.2, 0.9}, 20);
    for (const auto& [map, value] :
         std::vector<std::pair<overlay::Colormap, double>>{{overlay::Colormap::Hot, 7},
                                                           {overlay::Colormap::Viridis, 8},
                                                           {overlay::Colormap::TwoSided, -7},
                                                           {overlay::Colormap::TwoSided, 9}}) {
        const double v = value;
        auto ball = field(g, [&](const Vec3d& p) { return length(p - centre) <= 25 ? v : 0.0; });
        SceneSetup s = setupFor(StandardView::Anterior, true);
        s.scene.appearance.scalarOpacity = transfer::PiecewiseFunction({{-1000, 0}, {3000, 0}});
        // Thin steps and a low opacity: the ball's trilinear rim (values between 0 and the
        // ball's) weighs little against its inside.
        s.scene.quality.sampleDistanceMm = 0.25;
        s.scene.overlay = OverlayVolume{ball, {map, 5, 10, 0.15f}};
        const Image img = render(s.scene, s.params);
        double px = 0, py = 0;
        projectToPixel(s.scene.camera, 128, centre, px, py);
        const auto got = img.pixel(int(std::lround(px)), int(std::lround(py)));
        const double t = (std::fabs(v) - 5) / 5;
        const Vec3f want = overlay::colorAt(map, float(v < 0 ? -t : t));
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(double(got[std::size_t(c)]), 255.0 * want[c], 6)
                << overlay::toString(map) << " " << v << " channel " << c;
        }
    }
}

TEST(OverlayRender, IdenticalForAnyThreadCountAndTileSize) {
    const Vec3d centre = spotCentre();
    SceneSetup s = setupFor(StandardView::Left, false);
    s.scene.overlay = OverlayVolume{hotSpot(centre), {overlay::Colormap::Jet, 2, 10, 0.6f}};
    s.params.threads = 1;
    const Image one = render(s.scene, s.params);
    for (const int threads : {2, 5}) {
        s.params.threads = threads;
        s.params.tileSize = threads == 5 ? 7 : 16;
        EXPECT_EQ(render(s.scene, s.params).rgba, one.rgba) << threads << " threads";
    }
}

// Renderer keeps the prepared overlay across frames: every frame equals the one-shot render,
// through changes of the style, the overlay, the camera and the appearance.
TEST(OverlayRender, RendererFramesEqualOneShotRendersThroughChanges) {
    SceneSetup s = setupFor(StandardView::Anterior, false);
    const auto spot = hotSpot(spotCentre());
    Renderer renderer;
    auto check = [&](const char* what) {
        auto kept = renderer.render(s.scene, s.params);
        ASSERT_TRUE(kept) << kept.error().describe();
        EXPECT_EQ(kept->image.rgba, render(s.scene, s.params).rgba) << what;
    };
    s.scene.overlay = OverlayVolume{spot, {overlay::Colormap::Hot, 4, 10, 0.8f}};
    check("first");
    check("again");
    s.scene.overlay->style = {overlay::Colormap::Viridis, 2, 10, 0.5f};
    check("style");
    s.scene.camera = setupFor(StandardView::Left, false).scene.camera;
    check("camera");
    s.scene.appearance.scalarOpacity =
        transfer::PiecewiseFunction({{-500, 0}, {-100, 0.004}, {2000, 0.01}});
    check("appearance");
    s.scene.overlay->volume = hotSpot(spotCentre() + Vec3d{-20, 0, 0}, 8);
    check("overlay");
    s.scene.overlay.reset();
    check("none");
}

TEST(OverlayRender, ScalarKernelsAndReferenceAgreeWithTheSimdOnes) {
    const Vec3d centre = spotCentre();
    SceneSetup s = setupFor(StandardView::Anterior, true);
    s.scene.overlay = OverlayVolume{hotSpot(centre), {overlay::Colormap::Hot, 3, 10, 0.7f}};
    const Image simd = render(s.scene, s.params);
    s.params.simd = false;
    const Image scalar = render(s.scene, s.params);
    int worst = 0;
    for (std::size_t i = 0; i < simd.rgba.size(); ++i)
        worst = std::max(worst, std::abs(int(simd.rgba[i]) - int(scalar.rgba[i])));
    EXPECT_LE(worst, 2);  // the composite kernels' float rounding (RenderParams::simd)
    s.params.reference = true;
    const Image reference = render(s.scene, s.params);
    double sum = 0;
    for (std::size_t i = 0; i < simd.rgba.size(); ++i)
        sum += std::abs(int(simd.rgba[i]) - int(reference.rgba[i]));
    EXPECT_LT(sum / double(simd.rgba.size()), 1.5);
}

TEST(OverlayRender, OtherModesAreRefused) {
    SceneSetup s = setupFor(StandardView::Anterior, true);
    s.scene.overlay = OverlayVolume{hotSpot({0, 0, 0}), {overlay::Colormap::Hot, 3, 10, 0.7f}};
    for (const RenderMode mode : {RenderMode::Mip, RenderMode::MinIp, RenderMode::Average}) {
        s.scene.mode = mode;
        const auto r = renderImage(s.scene, s.params);
        ASSERT_FALSE(r);
        EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
        EXPECT_NE(r.error().message.find("composite"), std::string::npos) << r.error().message;
    }
    s.scene.mode = RenderMode::Composite;
    s.scene.overlay->style.low = 20;  // above high
    EXPECT_FALSE(renderImage(s.scene, s.params));
    s.scene.overlay->volume.reset();
    EXPECT_FALSE(renderImage(s.scene, s.params));
}

}  // namespace
}  // namespace lucent::render
