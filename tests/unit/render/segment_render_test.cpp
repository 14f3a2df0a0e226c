// Segments in 3D (Scene::segments): a label ball in a grid rotated and scaled against the
// anatomy's lands where its centre projects, at its radius, in its colour, lit as a smooth
// sphere; hidden labels vanish; the image is the same for any thread count and with the
// Renderer's cached field.
#include <gtest/gtest.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/render/segment_layer.h>
#include <lucent/transfer/appearance.h>

#include <cmath>

#include "render_test_util.h"
#include "support/label_fixtures.h"

namespace lucent::render {

namespace {

constexpr int kSize = 128;
constexpr double kHalfViewMm = 32;  // parallel scale: 2 pixels per mm
const Vec3d kCentreA{35.3, 26.3, 33.0};
const Vec3d kCentreB{18.0, 44.0, 30.0};
constexpr double kRadiusA = 11;
constexpr double kRadiusB = 6;

// Anatomy: 64^3 voxels of 1 mm, values a ramp along x (visible through the mr preset).
std::shared_ptr<const Volume> anatomy() {
    VolumeGeometry g;
    g.dims = {64, 64, 64};
    return testutil::makeVolume(g, [](const Vec3d& p) { return 10.0 * p.x; });
}

// Two balls (labels 1 and 2) in a grid turned 30 degrees with spacing 0.7 x 0.9 x 1.1 mm.
std::shared_ptr<const Volume> labelBalls() {
    const auto g = test::rotatedGrid({31.5, 31.5, 31.5}, 30, {0.7, 0.9, 1.1}, 30);
    Volume v = test::ballLabels(g, kCentreA, kRadiusA, 1);
    const Volume b = test::ballLabels(g, kCentreB, kRadiusB, 2);
    for (std::int64_t k = 0; k < g.dims.z; ++k)
        for (std::int64_t j = 0; j < g.dims.y; ++j)
            for (std::int64_t i = 0; i < g.dims.x; ++i) {
                if (b.value(i, j, k) > 0)
                    v.setValue(i, j, k, 2);
            }
    return std::make_shared<const Volume>(std::move(v));
}

// The anatomy's scene, a parallel camera looking along +z (+x right, +y down), segments only
// unless anatomyOpacity says otherwise, transparent background.
SceneSetup sceneWith(const std::shared_ptr<const Volume>& volume,
                     std::shared_ptr<SegmentLayer> layer) {
    RenderOptions o;
    o.width = o.height = kSize;
    o.preset = "mr-default";
    o.transparent = true;
    auto setup = buildScene(volume, o);
    EXPECT_TRUE(setup) << setup.error().describe();
    Camera& c = setup->scene.camera;
    c = Camera{};
    c.parallel = true;
    c.focalPoint = {31.5, 31.5, 31.5};
    c.position = c.focalPoint - Vec3d{0, 0, 1000};
    c.viewUp = {0, -1, 0};
    c.parallelScale = kHalfViewMm;
    if (layer)
        setup->scene.segments = {std::move(layer)};
    return *setup;
}

std::shared_ptr<SegmentLayer> layerShowing(std::vector<SegmentLabel> shown,
                                           double anatomyOpacity = 0) {
    auto layer = std::make_shared<SegmentLayer>();
    layer->labels = labelBalls();
    layer->shown = std::move(shown);
    layer->anatomyOpacity = anatomyOpacity;
    layer->specular = 0;  // the lit colour is then (ambient + diffuse N.L) times the table's
    return layer;
}

// Pixel of a world point (x, y) in the image.
double columnOf(double xMm) {
    return (xMm - 31.5 + kHalfViewMm) / (2 * kHalfViewMm) * kSize - 0.5;
}
double rowOf(double yMm) {
    return (yMm - 31.5 + kHalfViewMm) / (2 * kHalfViewMm) * kSize - 0.5;
}
constexpr double kPixelsPerMm = kSize / (2 * kHalfViewMm);

struct Blob {
    double area = 0, cx = 0, cy = 0;
};

// The opaque pixels (alpha > 127) whose colour is nearest to `rgb`.
Blob blobOf(const Image& img) {
    Blob b;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            if (img.pixel(x, y)[3] > 127) {
                b.area += 1;
                b.cx += x;
                b.cy += y;
            }
        }
    if (b.area > 0) {
        b.cx /= b.area;
        b.cy /= b.area;
    }
    return b;
}

const std::array<double, 3> kBlue{0.2, 0.6, 0.9};
const std::array<double, 3> kOrange{1.0, 0.5, 0.1};

}  // namespace

TEST(SegmentRender, BallInARotatedScaledGridLandsAtItsProjectedCentreAndRadius) {
    auto setup = sceneWith(anatomy(), layerShowing({{1, kBlue, 1}}));
    auto r = renderImage(setup.scene, setup.params);
    ASSERT_TRUE(r) << r.error().describe();
    const Blob b = blobOf(r->image);
    EXPECT_NEAR(b.cx, columnOf(kCentreA.x), 1.0);
    EXPECT_NEAR(b.cy, rowOf(kCentreA.y), 1.0);
    EXPECT_NEAR(std::sqrt(b.area / M_PI), kRadiusA * kPixelsPerMm, 1.0);
}

TEST(SegmentRender, HiddenLabelsVanishAndShownOnesAppear) {
    auto one = sceneWith(anatomy(), layerShowing({{1, kBlue, 1}}));
    auto both = sceneWith(anatomy(), layerShowing({{1, kBlue, 1}, {2, kOrange, 1}}));
    auto r1 = renderImage(one.scene, one.params);
    auto r2 = renderImage(both.scene, both.params);
    ASSERT_TRUE(r1 && r2);
    // Label 2's centre: empty with it hidden, orange with it shown.
    const int x = int(std::lround(columnOf(kCentreB.x))), y = int(std::lround(rowOf(kCentreB.y)));
    EXPECT_EQ(r1->image.pixel(x, y)[3], 0);
    const auto px = r2->image.pixel(x, y);
    EXPECT_EQ(px[3], 255);
    EXPECT_GT(px[0], px[2]);  // orange, not blue
    const Blob b1 = blobOf(r1->image), b2 = blobOf(r2->image);
    EXPECT_NEAR(b2.area - b1.area, M_PI * std::pow(kRadiusB * kPixelsPerMm, 2), 0.1 * b1.area);
}

TEST(SegmentRender, ColourAtTheCentreIsTheTableColourAndShadingFollowsTheSphereNormal) {
    auto setup = sceneWith(anatomy(), layerShowing({{1, kBlue, 1}}));
    auto r = renderImage(setup.scene, setup.params);
    ASSERT_TRUE(r);
    const double cx = columnOf(kCentreA.x), cy = rowOf(kCentreA.y);
    const auto centre = r->image.pixel(int(std::lround(cx)), int(std::lround(cy)));
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(centre[std::size_t(c)], 255 * kBlue[std::size_t(c)], 3) << "channel " << c;
    // Along the row through the centre, N.L = sqrt(1 - (d / R)^2) for the analytic sphere;
    // the lit linear colour is (ambient + diffuse N.L) times the table's. A voxel staircase
    // would put flat facets (N.L = 1 on a face, jumping at its edges: errors up to ~0.3) far
    // outside this band; what is left is the label voxels' faint imprint (~0.06).
    const double rPx = kRadiusA * kPixelsPerMm;
    const int row = int(std::lround(cy));
    const double blue = transfer::srgbToLinear(kBlue[2]);
    int checked = 0;
    double worst = 0;
    for (int x = 0; x < kSize; ++x) {
        const double d = (x - cx) / rPx;
        if (std::abs(d) > 0.9)
            continue;
        const double rowOffset = (row - cy) / rPx;
        const double ndl = std::sqrt(std::max(0.0, 1 - d * d - rowOffset * rowOffset));
        const double expected = 0.3 + 0.7 * ndl;
        const double got = transfer::srgbToLinear(r->image.pixel(x, row)[2] / 255.0) / blue;
        worst = std::max(worst, std::abs(got - expected));
        ++checked;
    }
    EXPECT_GT(checked, 30);
    EXPECT_LT(worst, 0.08);
}

TEST(SegmentRender, SameImageForAnyThreadCountAndWithTheCachedField) {
    auto setup = sceneWith(anatomy(), layerShowing({{1, kBlue, 1}, {2, kOrange, 0.6}}, 0.5));
    setup.params.threads = 1;
    auto one = renderImage(setup.scene, setup.params);
    setup.params.threads = 4;
    auto four = renderImage(setup.scene, setup.params);
    Renderer renderer;
    auto cached1 = renderer.render(setup.scene, setup.params);
    auto cached2 = renderer.render(setup.scene, setup.params);
    ASSERT_TRUE(one && four && cached1 && cached2);
    EXPECT_EQ(one->image.rgba, four->image.rgba);
    EXPECT_EQ(one->image.rgba, cached1->image.rgba);
    EXPECT_EQ(one->image.rgba, cached2->image.rgba);
    // A change of visibility rebuilds the field: label 2 hidden, its pixels change.
    auto hidden = setup;
    hidden.scene.segments = {layerShowing({{1, kBlue, 1}}, 0.5)};
    auto h = renderer.render(hidden.scene, hidden.params);
    auto hRef = renderImage(hidden.scene, hidden.params);
    ASSERT_TRUE(h && hRef);
    EXPECT_EQ(h->image.rgba, hRef->image.rgba);
    EXPECT_NE(h->image.rgba, one->image.rgba);
}

TEST(SegmentRender, AnatomyOpacityWeighsTheAnatomyAndNothingShownIsThePlainRender) {
    const auto volume = anatomy();
    auto plain = sceneWith(volume, nullptr);
    auto rPlain = renderImage(plain.scene, plain.params);
    auto none = sceneWith(volume, layerShowing({}, 0.5));
    auto rNone = renderImage(none.scene, none.params);
    ASSERT_TRUE(rPlain && rNone);
    EXPECT_EQ(rPlain->image.rgba, rNone->image.rgba);
    // Away from the balls, anatomy opacity 0.5 halves the anatomy's alpha.
    auto half = sceneWith(volume, layerShowing({{1, kBlue, 1}}, 0.5));
    auto rHalf = renderImage(half.scene, half.params);
    ASSERT_TRUE(rHalf);
    const int x = 120, y = 120;
    const double aPlain = rPlain->image.pixel(x, y)[3], aHalf = rHalf->image.pixel(x, y)[3];
    ASSERT_GT(aPlain, 50);
    EXPECT_NEAR(aHalf, 0.5 * aPlain, 1.5);
}

TEST(SegmentRender, RefusesProjectionModesAndBadParameters) {
    auto setup = sceneWith(anatomy(), layerShowing({{1, kBlue, 1}}));
    auto mip = setup;
    mip.scene.mode = RenderMode::Mip;
    auto r = renderImage(mip.scene, mip.params);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
    for (double bad : {-0.1, 1.5, std::nan("")}) {
        auto s = setup;
        auto layer = layerShowing({{1, kBlue, 1}});
        layer->anatomyOpacity = bad;
        s.scene.segments = {layer};
        EXPECT_FALSE(renderImage(s.scene, s.params)) << bad;
    }
}

}  // namespace lucent::render
