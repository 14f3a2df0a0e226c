// Several segment layers in one scene (Scene::segments, `--segmentation` repeated): two files
// with one ball each draw as one file with both balls does, and a tumour inside a translucent
// organ of another file shows through it, composited as the front-to-back formula says.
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

constexpr int kSize = 96;
const Vec3d kCentre{31.5, 31.5, 31.5};

std::shared_ptr<const Volume> anatomy() {
    VolumeGeometry g;
    g.dims = {64, 64, 64};
    return testutil::makeVolume(g, [](const Vec3d& p) { return 10.0 * p.x; });
}

// One grid for every label map below (turned and anisotropic, unlike the anatomy's).
VolumeGeometry labelGrid() {
    return test::rotatedGrid(kCentre, 30, {0.7, 0.9, 1.1}, 30);
}

std::shared_ptr<const Volume> ball(const Vec3d& centre, double radiusMm, int label) {
    return std::make_shared<const Volume>(test::ballLabels(labelGrid(), centre, radiusMm, label));
}

std::shared_ptr<const SegmentLayer> layer(std::shared_ptr<const Volume> labels,
                                          std::vector<SegmentLabel> shown) {
    auto out = std::make_shared<SegmentLayer>();
    out->labels = std::move(labels);
    out->shown = std::move(shown);
    out->anatomyOpacity = 0;
    out->specular = 0;
    return out;
}

// Segments only, parallel view along +z, transparent background.
Result<RenderResult> renderLayers(std::vector<std::shared_ptr<const SegmentLayer>> layers) {
    RenderOptions o;
    o.preset = "mr-default";
    o.width = o.height = kSize;
    o.transparent = true;
    auto setup = buildScene(anatomy(), o);
    EXPECT_TRUE(setup) << setup.error().describe();
    Camera& c = setup->scene.camera;
    c = Camera{};
    c.parallel = true;
    c.focalPoint = kCentre;
    c.position = kCentre - Vec3d{0, 0, 1000};
    c.viewUp = {0, -1, 0};
    c.parallelScale = 32;
    setup->scene.segments = std::move(layers);
    return renderImage(setup->scene, setup->params);
}

const std::array<double, 3> kRed{0.5, 0, 0}, kBlue{0, 0, 1}, kGreen{0, 0.8, 0.2};

// Premultiplied linear light of channel `ch` of a straight-alpha sRGB pixel.
double premultiplied(const std::array<std::uint8_t, 4>& p, int ch) {
    return transfer::srgbToLinear(p[std::size_t(ch)] / 255.0) * (p[3] / 255.0);
}

}  // namespace

TEST(SegmentLayers, TwoFilesDrawAsOneFileWithBothLabels) {
    const Vec3d a{22, 30, 31}, b{42, 34, 30};
    Volume both = test::ballLabels(labelGrid(), a, 8, 1);
    const Volume second = test::ballLabels(labelGrid(), b, 6, 2);
    auto into = both.voxels<std::uint16_t>();
    const auto from = second.voxels<std::uint16_t>();
    for (std::size_t n = 0; n < into.size(); ++n) {
        if (from[n] > 0)
            into[n] = 2;
    }
    auto one = renderLayers(
        {layer(std::make_shared<const Volume>(std::move(both)), {{1, kBlue, 1}, {2, kGreen, 1}})});
    auto two = renderLayers(
        {layer(ball(a, 8, 1), {{1, kBlue, 1}}), layer(ball(b, 6, 1), {{1, kGreen, 1}})});
    ASSERT_TRUE(one && two);
    const auto& p = one->image.rgba;
    const auto& q = two->image.rgba;
    ASSERT_EQ(p.size(), q.size());
    std::size_t differing = 0;
    int worst = 0;
    for (std::size_t n = 0; n < p.size(); ++n) {
        const int d = std::abs(int(p[n]) - int(q[n]));
        differing += d > 0;
        worst = std::max(worst, d);
    }
    // The same blurred fields, on sub-grids that start at other voxels: float rounding only.
    EXPECT_LE(worst, 2);
    EXPECT_LT(double(differing) / double(p.size()), 0.001);
    // Both balls are there, each in its colour.
    const auto at = [&](const Vec3d& w) {
        const int x = int(std::lround((w.x - kCentre.x + 32) / 64 * kSize - 0.5));
        const int y = int(std::lround((w.y - kCentre.y + 32) / 64 * kSize - 0.5));
        return two->image.pixel(x, y);
    };
    EXPECT_GT(at(a)[2], 200);
    EXPECT_GT(at(b)[1], 150);
}

TEST(SegmentLayers, ATumourInsideATranslucentOrganOfAnotherFileShows) {
    const auto organ = layer(ball(kCentre, 20, 1), {{1, kBlue, 0.3}});
    const auto tumour = layer(ball(kCentre, 6, 1), {{1, kRed, 1}});
    auto organOnly = renderLayers({organ});
    auto tumourOnly = renderLayers({tumour});
    auto both = renderLayers({organ, tumour});
    ASSERT_TRUE(organOnly && tumourOnly && both);
    const int c = kSize / 2;
    const auto o = organOnly->image.pixel(c, c);
    const auto t = tumourOnly->image.pixel(c, c);
    const auto b = both->image.pixel(c, c);
    // Front to back in linear light: the organ's surface (alpha 0.3), then the tumour behind.
    EXPECT_NEAR(o[3] / 255.0, 0.3, 0.01);
    for (int ch = 0; ch < 3; ++ch) {
        const double expected = premultiplied(o, ch) + (1 - 0.3) * premultiplied(t, ch);
        EXPECT_NEAR(premultiplied(b, ch), expected, 0.02) << "channel " << ch;
    }
    EXPECT_EQ(b[3], 255);
    EXPECT_GT(b[0], o[0] + 60);  // red shows through the blue organ
    // The order of the layers does not matter for what is in front.
    auto swapped = renderLayers({tumour, organ});
    ASSERT_TRUE(swapped);
    EXPECT_EQ(swapped->image.rgba, both->image.rgba);
}

TEST(SegmentLayers, TooManyLayersAreRefused) {
    std::vector<std::shared_ptr<const SegmentLayer>> many(
        kMaxSegmentLayers + 1, layer(ball(kCentre, 5, 1), {{1, kRed, 1}}));
    const auto r = renderLayers(many);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().describe().find("segment layers"), std::string::npos);
}

}  // namespace lucent::render
