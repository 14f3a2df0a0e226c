// Curved reformation against planar slices, DICOM window/level at hand-computed points, and
// orientation labels.
#include <gtest/gtest.h>
#include <lucent/mpr/labels.h>
#include <lucent/mpr/plane.h>
#include <lucent/mpr/reslice.h>
#include <lucent/mpr/window_level.h>

#include <cstdint>
#include <vector>

namespace lucent::mpr {

namespace {

Volume codedVolume(const Vec3i& dims) {
    VolumeGeometry g;
    g.dims = dims;
    g.originMm = {3, -2, 7};
    auto v = Volume::create(g, VoxelType::Int16);
    LUCENT_CHECK(v.has_value());
    for (std::int64_t k = 0; k < dims.z; ++k)
        for (std::int64_t j = 0; j < dims.y; ++j)
            for (std::int64_t i = 0; i < dims.x; ++i)
                v->setValue(i, j, k, double(i + 30 * j + 500 * k));
    return std::move(v).value();
}

}  // namespace

// A straight path running inferior at fixed y, with the cross direction +x, is the coronal
// plane through it: same pixels, same values.
TEST(CurvedReformat, StraightLineEqualsCoronalSlice) {
    const Volume vol = codedVolume({20, 10, 15});
    const Affine3 w = vol.worldFromIndex();
    const std::vector<Vec3d> path{w.apply({10, 4, 14}), w.apply({10, 4, 7}), w.apply({10, 4, 0})};
    for (auto interp :
         {SliceInterpolation::Nearest, SliceInterpolation::Linear, SliceInterpolation::Cubic}) {
        CurvedOptions co;
        co.interpolation = interp;
        co.widthMm = 21;
        auto cpr = curvedReformat(vol, path, co);
        ASSERT_TRUE(cpr) << cpr.error().describe();
        ASSERT_EQ(cpr->width, 21);
        ASSERT_EQ(cpr->height, 15);
        EXPECT_TRUE(cpr->geometry.planar);
        ResliceOptions ro;
        ro.interpolation = interp;
        auto cor = reslice(vol, *planeAtIndex(Orientation::Coronal, vol.geometry(), 4), ro);
        ASSERT_TRUE(cor);
        ASSERT_EQ(cor->width, 20);
        for (int y = 0; y < 15; ++y) {
            for (int x = 0; x < 20; ++x) {
                ASSERT_TRUE(cpr->inside(x, y));
                ASSERT_EQ(cpr->at(x, y), cor->at(x, y)) << x << "," << y;
                ASSERT_EQ(cpr->at(x, y), float(x + 30 * 4 + 500 * (14 - y)));
            }
            EXPECT_FALSE(cpr->inside(20, y));  // x index 20 is beyond the last voxel
        }
    }
}

// An L-shaped path (down, then posterior): the rotation-minimising frame keeps the cross
// direction at +x through the bend, so each row is a line of voxels along i.
TEST(CurvedReformat, BentPathKeepsTheCrossDirection) {
    const Volume vol = codedVolume({12, 12, 12});
    const Affine3 w = vol.worldFromIndex();
    const std::vector<Vec3d> path{w.apply({5, 2, 10}), w.apply({5, 2, 4}), w.apply({5, 9, 4})};
    CurvedOptions co;
    co.widthMm = 11;
    auto cpr = curvedReformat(vol, path, co);
    ASSERT_TRUE(cpr);
    ASSERT_EQ(cpr->width, 11);
    ASSERT_EQ(cpr->height, 14);  // 6 + 7 mm at 1 mm
    EXPECT_FALSE(cpr->geometry.planar);
    for (int r = 0; r < 14; ++r) {
        const int j = r <= 6 ? 2 : 2 + (r - 6);
        const int k = r <= 6 ? 10 - r : 4;
        for (int x = 0; x < 11; ++x)
            ASSERT_EQ(cpr->at(x, r), float(x + 30 * j + 500 * k)) << x << "," << r;
    }
}

TEST(CurvedReformat, BadPathsAreRefused) {
    const Volume vol = codedVolume({8, 8, 8});
    const Affine3 w = vol.worldFromIndex();
    auto usage = [](const Result<SliceImage>& r) {
        ASSERT_FALSE(r);
        EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument) << r.error().describe();
        EXPECT_EQ(exitCodeFor(r.error().code), 1);
    };
    const std::vector<Vec3d> one{w.apply({1, 1, 1})};
    usage(curvedReformat(vol, one, {}));
    const std::vector<Vec3d> none;
    usage(curvedReformat(vol, none, {}));
    const std::vector<Vec3d> same{w.apply({1, 1, 1}), w.apply({1, 1, 1})};
    usage(curvedReformat(vol, same, {}));
    const std::vector<Vec3d> outside{w.apply({1, 1, 1}), w.apply({1, 1, 40})};
    auto r = curvedReformat(vol, outside, {});
    usage(r);
    EXPECT_NE(r.error().message.find("outside"), std::string::npos);
    const std::vector<Vec3d> nan{w.apply({1, 1, 1}), {NAN, 0, 0}};
    usage(curvedReformat(vol, nan, {}));
}

// DICOM PS3.3 C.11.2.1.2.1 with W = 80, L = 40 (computed by hand):
//   x <= 0 -> 0; x > 79 -> 255; else round(((x - 39.5) / 79 + 0.5) * 255).
TEST(WindowLevel, MatchesTheDicomLinearFormula) {
    const WindowLevel brain{80, 40};
    EXPECT_EQ(applyWindow(-1000, brain), 0);
    EXPECT_EQ(applyWindow(0, brain), 0);
    EXPECT_EQ(applyWindow(0.5, brain), 2);   // 1.614
    EXPECT_EQ(applyWindow(20, brain), 65);   // 64.557
    EXPECT_EQ(applyWindow(40, brain), 129);  // 129.114
    EXPECT_EQ(applyWindow(60, brain), 194);  // 193.671
    EXPECT_EQ(applyWindow(79, brain), 255);
    EXPECT_EQ(applyWindow(3000, brain), 255);
    // Lung W1500 L-600: lower edge -1350, upper edge 149.
    const WindowLevel lung{1500, -600};
    EXPECT_EQ(applyWindow(-1350, lung), 0);
    EXPECT_EQ(applyWindow(-600, lung), 128);  // (0.5/1499 + 0.5) * 255 = 127.585
    EXPECT_EQ(applyWindow(150, lung), 255);
    // Narrow float window uses LINEAR_EXACT: centre maps to the middle.
    EXPECT_EQ(applyWindow(0.5, WindowLevel{0.5, 0.5}), 128);  // 127.5 rounds up
    EXPECT_EQ(applyWindow(0.2, WindowLevel{0.5, 0.5}), 0);
}

TEST(WindowLevel, PresetsAndValidation) {
    ASSERT_TRUE(windowPreset("brain"));
    EXPECT_EQ(windowPreset("brain")->window, 80);
    EXPECT_EQ(windowPreset("brain")->level, 40);
    EXPECT_EQ(windowPreset("lung")->level, -600);
    EXPECT_EQ(windowPreset("mediastinum")->window, 350);
    for (const char* name : {"subdural", "stroke", "bone", "abdomen", "liver"})
        EXPECT_TRUE(windowPreset(name)) << name;
    EXPECT_FALSE(windowPreset("nonsense"));
    EXPECT_EQ(windowPresets().size(), 8u);
    EXPECT_FALSE(validate(WindowLevel{0, 40}));
    EXPECT_FALSE(validate(WindowLevel{-5, 40}));
    EXPECT_FALSE(validate(WindowLevel{NAN, 40}));
    EXPECT_TRUE(validate(WindowLevel{1, 40}));
    const WindowLevel full = fullRangeWindow({-1024, 3071});
    EXPECT_EQ(full.window, 4095);
    EXPECT_EQ(full.level, 1023.5);
}

TEST(WindowLevel, OutsidePixelsAreBlack) {
    SliceImage s;
    s.width = 2;
    s.height = 1;
    s.values = {100, 100};
    s.mask = {1, 0};
    const std::vector<std::uint8_t> g = windowImage(s, {80, 40});
    EXPECT_EQ(g[0], 255);
    EXPECT_EQ(g[1], 0);
}

TEST(Labels, EdgeLettersFollowThePlaneAxes) {
    auto check = [](Orientation o, const char* expected) {
        const Plane p = Plane::standard(o, {});
        const EdgeLabels l = edgeLabels(p.u, p.v);
        EXPECT_EQ(std::string({l.left, l.right, l.top, l.bottom}), expected) << toString(o);
    };
    check(Orientation::Axial, "RLAP");
    check(Orientation::Coronal, "RLSI");
    check(Orientation::Sagittal, "APSI");
}

TEST(Labels, GlyphsAndDrawing) {
    for (char c : std::string("APLRSI")) EXPECT_NE(glyph5x7(c), nullptr) << c;
    EXPECT_EQ(glyph5x7('X'), nullptr);
    EXPECT_EQ(glyph5x7('L')[6], 0b11111);  // the foot of the L
    const int w = 64, h = 48;
    std::vector<std::uint8_t> img(std::size_t(w * h), 128);
    drawEdgeLabels(img, w, h, {'R', 'L', 'A', 'P'});
    auto whiteIn = [&](int x0, int x1, int y0, int y1) {
        int n = 0;
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) n += img[std::size_t(y * w + x)] == 255;
        return n;
    };
    EXPECT_GT(whiteIn(0, 10, 18, 30), 5);      // left edge
    EXPECT_GT(whiteIn(w - 10, w, 18, 30), 5);  // right edge
    EXPECT_GT(whiteIn(26, 38, 0, 10), 5);      // top
    EXPECT_GT(whiteIn(26, 38, h - 10, h), 5);  // bottom
    EXPECT_EQ(whiteIn(15, 49, 12, 36), 0);     // centre untouched
    // The letter L at scale 1 drawn at (0,0): column 0 rows 0..6 white, row 6 columns 0..4 white.
    std::vector<std::uint8_t> small(std::size_t(10 * 10), 128);
    drawLetter(small, 10, 10, 1, 1, 'L', 1);
    for (int r = 0; r < 7; ++r) EXPECT_EQ(small[std::size_t((1 + r) * 10 + 1)], 255);
    for (int c = 0; c < 5; ++c) EXPECT_EQ(small[std::size_t(7 * 10 + 1 + c)], 255);
    EXPECT_EQ(small[std::size_t(1 * 10 + 2)], 0);  // outline beside the stem
}

}  // namespace lucent::mpr
