// Golden images: 128x128 renders of generated phantoms compared with references in
// tests/golden/references/ under the STYLE.md perceptual tolerance (CIELAB dE76 after a 3x3
// average: a pixel fails above 2.3; the case fails if more than 0.5% of pixels fail or the
// mean dE exceeds 0.5). On failure <case>.actual.png and <case>.diff.png are written to the
// working directory; LUCENT_UPDATE_GOLDEN=1 rewrites the references.
#include <gtest/gtest.h>
#include <lucent/io/png_reader.h>
#include <lucent/io/png_writer.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/render/segment_layer.h>
#include <lucent/volume/phantom.h>
#include <support/test_support.h>

#include <cmath>
#include <cstdlib>

namespace lucent::render {
namespace {

struct Lab {
    double l, a, b;
};

Lab toLab(double r, double g, double b) {
    auto lin = [](double c) {
        return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
    };
    r = lin(r);
    g = lin(g);
    b = lin(b);
    // sRGB D65 -> XYZ -> CIELAB.
    const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
    const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    const double z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
    auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; };
    return {116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))};
}

// Colour composited over mid grey (so alpha differences count) and 3x3 box-averaged.
std::vector<Lab> labImage(int w, int h, const std::vector<std::uint8_t>& rgba) {
    std::vector<Lab> out(std::size_t(w) * std::size_t(h));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            double c[3] = {0, 0, 0};
            int n = 0;
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xx = std::clamp(x + dx, 0, w - 1), yy = std::clamp(y + dy, 0, h - 1);
                    const std::uint8_t* p =
                        &rgba[4 * (std::size_t(yy) * std::size_t(w) + std::size_t(xx))];
                    const double a = p[3] / 255.0;
                    for (int k = 0; k < 3; ++k) c[k] += p[k] / 255.0 * a + 0.5 * (1 - a);
                    ++n;
                }
            }
            out[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
                toLab(c[0] / n, c[1] / n, c[2] / n);
        }
    }
    return out;
}

std::shared_ptr<const Volume> goldenHead() {
    static auto volume = [] {
        HeadPhantomOptions o;
        o.dims = {80, 96, 80};
        o.spacingMm = {2.4, 2.4, 2.4};
        return std::make_shared<const Volume>(makeHeadPhantom(o).value());
    }();
    return volume;
}

struct GoldenCase {
    const char* name;
    const char* preset;
    const char* mode;
    std::vector<double> iso;
    double azimuth;
    bool shade;
    bool cropInside = false;  // keep the inside of the head only (MinIP)
    bool segments = false;    // label balls at the markers, anatomy at half opacity
};

// Balls of labels 1 and 2 (6 and 9 mm) at the phantom's left and anterior markers, in a grid
// turned 30 degrees with spacing 1.3 x 1.7 x 1.1 mm.
std::shared_ptr<const SegmentLayer> markerBalls() {
    HeadPhantomOptions o;
    o.dims = {80, 96, 80};
    o.spacingMm = {2.4, 2.4, 2.4};
    const PhantomMarkers m = headPhantomMarkers(o);
    const Vec3d centre = (m.leftMm + m.anteriorMm) * 0.5;
    VolumeGeometry g;
    g.spacingMm = {1.3, 1.7, 1.1};
    const double half = length(m.leftMm - m.anteriorMm) / 2 + 14;
    for (int a = 0; a < 3; ++a) g.dims[a] = std::int64_t(2 * half / g.spacingMm[a]) + 1;
    const double t = 30 * M_PI / 180;
    g.direction =
        Mat3::fromColumns({std::cos(t), std::sin(t), 0}, {-std::sin(t), std::cos(t), 0}, {0, 0, 1});
    g.originMm = centre - g.direction * Vec3d{half, half, half};
    auto labels = Volume::create(g, VoxelType::UInt8).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k)
        for (std::int64_t j = 0; j < g.dims.y; ++j)
            for (std::int64_t i = 0; i < g.dims.x; ++i) {
                const Vec3d p = w.apply({double(i), double(j), double(k)});
                labels.setValue(i, j, k,
                                length(p - m.leftMm) <= 6       ? 1
                                : length(p - m.anteriorMm) <= 9 ? 2
                                                                : 0);
            }
    auto layer = std::make_shared<SegmentLayer>();
    layer->labels = std::make_shared<const Volume>(std::move(labels));
    layer->shown = {{1, {0.1, 0.8, 0.2}, 1}, {2, {0.9, 0.3, 0.8}, 1}};
    return layer;
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesReference) {
    const GoldenCase& c = GetParam();
    RenderOptions o;
    o.preset = c.preset;
    o.mode = renderModeFromString(c.mode);
    o.isoValues = c.iso;
    o.width = o.height = 128;
    o.azimuthDeg = c.azimuth;
    o.elevationDeg = 15;
    o.zoom = 1.6;
    o.noShade = !c.shade;
    if (c.cropInside)
        o.crop = CropBox{{20, 24, 30}, {59, 71, 60}};
    auto setup = buildScene(goldenHead(), o);
    ASSERT_TRUE(setup) << setup.error().describe();
    if (c.segments)
        setup->scene.segments = {markerBalls()};
    auto result = renderImage(setup->scene, setup->params);
    ASSERT_TRUE(result) << result.error().describe();
    const Image& img = result->image;

    const auto refPath =
        test::sourceDir() / "tests/golden/references" / (std::string(c.name) + ".png");
    const char* update = std::getenv("LUCENT_UPDATE_GOLDEN");
    if (update && std::string(update) == "1") {
        ASSERT_TRUE(io::writePng(refPath, img.width, img.height, 4, img.rgba));
        GTEST_SKIP() << "rewrote " << refPath;
    }
    auto ref = io::readPng(refPath);
    ASSERT_TRUE(ref) << ref.error().describe() << " (run with LUCENT_UPDATE_GOLDEN=1 to create it)";
    ASSERT_EQ(ref->width, img.width);
    ASSERT_EQ(ref->height, img.height);
    const auto la = labImage(img.width, img.height, img.rgba);
    const auto lb = labImage(ref->width, ref->height, ref->rgba);
    double sum = 0;
    std::size_t failing = 0;
    std::vector<std::uint8_t> diff(img.rgba.size());
    for (std::size_t i = 0; i < la.size(); ++i) {
        const double de = std::sqrt((la[i].l - lb[i].l) * (la[i].l - lb[i].l) +
                                    (la[i].a - lb[i].a) * (la[i].a - lb[i].a) +
                                    (la[i].b - lb[i].b) * (la[i].b - lb[i].b));
        sum += de;
        failing += de > 2.3 ? 1 : 0;
        const auto v = static_cast<std::uint8_t>(std::min(255.0, de * 25));
        diff[4 * i] = v;
        diff[4 * i + 1] = de > 2.3 ? 0 : v;
        diff[4 * i + 2] = de > 2.3 ? 0 : v;
        diff[4 * i + 3] = 255;
    }
    const double mean = sum / double(la.size());
    const double failingFraction = double(failing) / double(la.size());
    const bool ok = failingFraction <= 0.005 && mean <= 0.5;
    if (!ok) {
        (void)io::writePng(std::string(c.name) + ".actual.png", img.width, img.height, 4, img.rgba);
        (void)io::writePng(std::string(c.name) + ".diff.png", img.width, img.height, 4, diff);
    }
    EXPECT_TRUE(ok) << c.name << ": mean dE " << mean << ", " << 100 * failingFraction
                    << "% of pixels above dE 2.3 (see " << c.name << ".actual.png / .diff.png)";
}

INSTANTIATE_TEST_SUITE_P(
    Phantoms,
    Golden,
    ::testing::Values(GoldenCase{"composite_skin_bone", "ct-skin-bone", "", {}, 30, true},
                      GoldenCase{"composite_bone_unshaded", "ct-bone", "", {}, -30, false},
                      GoldenCase{"mip", "ct-mip", "mip", {}, 0, false},
                      GoldenCase{"minip", "ct-soft-tissue", "minip", {}, 0, false, true},
                      GoldenCase{"average", "generic", "average", {}, 90, false},
                      GoldenCase{
                          "isosurface", "ct-skin-bone", "isosurface", {-400, 350}, 30, true}),
    [](const auto& testInfo) { return std::string(testInfo.param.name); });

INSTANTIATE_TEST_SUITE_P(Segments,
                         Golden,
                         ::testing::Values(GoldenCase{
                             "composite_segments", "ct-skin-bone", "", {}, 30, true, false, true}),
                         [](const auto& testInfo) { return std::string(testInfo.param.name); });

}  // namespace
}  // namespace lucent::render
