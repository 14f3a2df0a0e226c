// Reslicing oracles: voxel planes at voxel centres (radiological layout, several directions),
// an analytic linear ramp, brute-force slab MIP/MinIP, the phantom's anatomical markers.
#include <gtest/gtest.h>
#include <lucent/mpr/plane.h>
#include <lucent/mpr/reslice.h>
#include <lucent/volume/phantom.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace lucent::mpr {

namespace {

// A volume whose voxel (i, j, k) holds i + 10 j + 100 k: every voxel distinct.
Volume indexCodedVolume(const Vec3i& dims,
                        const Vec3d& spacing,
                        const Vec3d& origin,
                        const Mat3& direction) {
    VolumeGeometry g;
    g.dims = dims;
    g.spacingMm = spacing;
    g.originMm = origin;
    g.direction = direction;
    auto v = Volume::create(g, VoxelType::Int16);
    LUCENT_CHECK(v.has_value());
    for (std::int64_t k = 0; k < dims.z; ++k)
        for (std::int64_t j = 0; j < dims.y; ++j)
            for (std::int64_t i = 0; i < dims.x; ++i)
                v->setValue(i, j, k, double(i + 10 * j + 100 * k));
    return std::move(v).value();
}

// Deterministic pseudo-random int16 values (LCG), for MIP oracles.
Volume noiseVolume(const Vec3i& dims) {
    VolumeGeometry g;
    g.dims = dims;
    g.spacingMm = {0.8, 0.8, 1.3};
    g.originMm = {-3, 4, 12};
    auto v = Volume::create(g, VoxelType::Int16);
    LUCENT_CHECK(v.has_value());
    std::uint32_t state = 12345;
    for (auto& x : v->voxels<std::int16_t>()) {
        state = state * 1664525u + 1013904223u;
        x = std::int16_t(int((state >> 16) % 2001) - 1000);
    }
    return std::move(v).value();
}

Vec3d worldOfPixel(const SliceImage& s, int x, int y) {
    return s.geometry.originMm + s.geometry.u * (x * s.geometry.pixelSpacingMm) +
           s.geometry.v * (y * s.geometry.pixelSpacingMm);
}

}  // namespace

// In LPS with identity direction, i runs to patient left and j to posterior; the axial image
// (left on the image's right, anterior at the top) is then the voxel plane as stored.
TEST(Reslice, AxialAtIndexIsVoxelPlaneIdentityDirection) {
    const Volume vol =
        indexCodedVolume({7, 5, 4}, {0.8, 0.8, 2.0}, {10, -20, 30}, Mat3::identity());
    for (auto interp :
         {SliceInterpolation::Nearest, SliceInterpolation::Linear, SliceInterpolation::Cubic}) {
        auto plane = planeAtIndex(Orientation::Axial, vol.geometry(), 2);
        ASSERT_TRUE(plane);
        ResliceOptions o;
        o.interpolation = interp;
        auto s = reslice(vol, *plane, o);
        ASSERT_TRUE(s) << s.error().describe();
        ASSERT_EQ(s->width, 7);
        ASSERT_EQ(s->height, 5);
        for (int y = 0; y < 5; ++y)
            for (int x = 0; x < 7; ++x) {
                ASSERT_TRUE(s->inside(x, y));
                ASSERT_EQ(s->at(x, y), float(x + 10 * y + 200))
                    << toString(interp) << " x=" << x << " y=" << y;
            }
        const Vec3d o0 = vol.worldFromIndex().apply({0, 0, 2});
        EXPECT_NEAR(length(s->geometry.originMm - o0), 0, 1e-9);
    }
}

// i points to patient right (-x): the image's right (patient left) is voxel i = 0's far side,
// so pixel x shows voxel i = nx-1-x.
TEST(Reslice, AxialAtIndexFlipsWhenIPointsRight) {
    Mat3 dir = Mat3::diagonal({-1, 1, 1});
    const Volume vol = indexCodedVolume({6, 4, 3}, {1.5, 1.5, 3}, {5, 5, 5}, dir);
    for (auto interp : {SliceInterpolation::Nearest, SliceInterpolation::Linear}) {
        auto plane = planeAtIndex(Orientation::Axial, vol.geometry(), 1);
        ASSERT_TRUE(plane);
        ResliceOptions o;
        o.interpolation = interp;
        auto s = reslice(vol, *plane, o);
        ASSERT_TRUE(s);
        ASSERT_EQ(s->width, 6);
        ASSERT_EQ(s->height, 4);
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 6; ++x) ASSERT_EQ(s->at(x, y), float((5 - x) + 10 * y + 100));
    }
}

// RAS-stored volume (i -> right, j -> anterior): both image axes flip.
TEST(Reslice, AxialAtIndexFlipsBothForRasStorage) {
    Mat3 dir = Mat3::diagonal({-1, -1, 1});
    const Volume vol = indexCodedVolume({6, 4, 3}, {1, 1, 1}, {0, 0, 0}, dir);
    auto plane = planeAtIndex(Orientation::Axial, vol.geometry(), 2);
    ASSERT_TRUE(plane);
    ResliceOptions o;
    o.interpolation = SliceInterpolation::Linear;
    auto s = reslice(vol, *plane, o);
    ASSERT_TRUE(s);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 6; ++x) ASSERT_EQ(s->at(x, y), float((5 - x) + 10 * (3 - y) + 200));
}

// A sagittally stored volume (i -> posterior, j -> inferior, k -> left): "axial index" picks
// the axis closest to z, which is j, and the image shows voxel (i = y, k = x).
TEST(Reslice, AxialIndexUsesTheAxisClosestToZ) {
    const Mat3 dir = Mat3::fromColumns({0, 1, 0}, {0, 0, -1}, {1, 0, 0});
    const Volume vol = indexCodedVolume({5, 6, 4}, {1, 2, 1}, {0, 0, 0}, dir);
    EXPECT_EQ(volumeAxisFor(Orientation::Axial, vol.geometry()), 1);
    auto plane = planeAtIndex(Orientation::Axial, vol.geometry(), 3);
    ASSERT_TRUE(plane);
    auto s = reslice(vol, *plane, {});
    ASSERT_TRUE(s);
    ASSERT_EQ(s->width, 4);
    ASSERT_EQ(s->height, 5);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 4; ++x) ASSERT_EQ(s->at(x, y), float(y + 10 * 3 + 100 * x));
}

TEST(Reslice, CoronalAndSagittalLayout) {
    const Volume vol = indexCodedVolume({5, 6, 4}, {1, 1, 1}, {0, 0, 0}, Mat3::identity());
    // Coronal: u = +x (i), v = -z: pixel (x, y) = voxel (x, j, nz-1-y).
    auto cor = reslice(vol, *planeAtIndex(Orientation::Coronal, vol.geometry(), 2), {});
    ASSERT_TRUE(cor);
    ASSERT_EQ(cor->width, 5);
    ASSERT_EQ(cor->height, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 5; ++x) ASSERT_EQ(cor->at(x, y), float(x + 20 + 100 * (3 - y)));
    // Sagittal: u = +y (j), v = -z: pixel (x, y) = voxel (i, x, nz-1-y).
    auto sag = reslice(vol, *planeAtIndex(Orientation::Sagittal, vol.geometry(), 1), {});
    ASSERT_TRUE(sag);
    ASSERT_EQ(sag->width, 6);
    ASSERT_EQ(sag->height, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 6; ++x) ASSERT_EQ(sag->at(x, y), float(1 + 10 * x + 100 * (3 - y)));
}

// f(p) = a.p + b in world coordinates is linear in the index, so trilinear (and Catmull-Rom,
// away from the clamped border) reproduce it exactly.
TEST(Reslice, ObliqueSliceOfLinearRampIsAnalytic) {
    VolumeGeometry g;
    g.dims = {40, 36, 30};
    g.spacingMm = {0.9, 1.1, 1.7};
    g.originMm = {-15, -20, 10};
    const double c = std::cos(0.3), s = std::sin(0.3);
    g.direction = Mat3::fromColumns({c, s, 0}, {-s * 0.9, c * 0.9, std::sqrt(1 - 0.81)}, {0, 0, 1});
    g.direction.setCol(2, normalize(cross(g.direction.col(0), g.direction.col(1))));
    auto vol = Volume::create(g, VoxelType::Float32);
    ASSERT_TRUE(vol);
    const Vec3d a{0.7, -1.3, 2.1};
    const double b = 5;
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k)
        for (std::int64_t j = 0; j < g.dims.y; ++j)
            for (std::int64_t i = 0; i < g.dims.x; ++i)
                vol->setValue(i, j, k, dot(a, w.apply(toDouble(Vec3i{i, j, k}))) + b);
    const Vec3d centre = w.apply({19.5, 17.5, 14.5});
    auto plane = Plane::oblique({0.3, -0.2, 1}, centre + Vec3d{1, 2, -3});
    ASSERT_TRUE(plane);
    const Affine3 toIndex = g.indexFromWorld();
    for (auto interp : {SliceInterpolation::Linear, SliceInterpolation::Cubic}) {
        ResliceOptions o;
        o.interpolation = interp;
        o.pixelSpacingMm = 0.63;
        auto img = reslice(*vol, *plane, o);
        ASSERT_TRUE(img) << img.error().describe();
        const double margin = interp == SliceInterpolation::Cubic ? 1.0 : 0.0;
        int checked = 0;
        for (int y = 0; y < img->height; ++y)
            for (int x = 0; x < img->width; ++x) {
                const Vec3d p = worldOfPixel(*img, x, y);
                const Vec3d q = toIndex.apply(p);
                const bool interior = q.x >= margin && q.y >= margin && q.z >= margin &&
                                      q.x <= double(g.dims.x - 1) - margin &&
                                      q.y <= double(g.dims.y - 1) - margin &&
                                      q.z <= double(g.dims.z - 1) - margin;
                if (!interior)
                    continue;
                ASSERT_TRUE(img->inside(x, y));
                const double expected = dot(a, p) + b;
                ASSERT_NEAR(img->at(x, y), expected, 2e-4 * (1 + std::abs(expected)))
                    << toString(interp) << " at " << x << "," << y;
                ++checked;
            }
        EXPECT_GT(checked, 1000);
    }
}

TEST(Reslice, FullThicknessSlabEqualsBruteForceExtremaAlongK) {
    const Volume vol = noiseVolume({16, 12, 9});
    auto plane = planeAtIndex(Orientation::Axial, vol.geometry(), 4);
    ASSERT_TRUE(plane);
    for (auto interp : {SliceInterpolation::Nearest, SliceInterpolation::Linear}) {
        for (auto mode : {SlabMode::Mip, SlabMode::MinIp}) {
            ResliceOptions o;
            o.interpolation = interp;
            o.slabThicknessMm = 1e6;  // thicker than the volume: covers all of it
            o.slabMode = mode;
            auto s = reslice(vol, *plane, o);
            ASSERT_TRUE(s);
            ASSERT_EQ(s->width, 16);
            ASSERT_EQ(s->height, 12);
            for (int y = 0; y < 12; ++y)
                for (int x = 0; x < 16; ++x) {
                    double best = vol.value(x, y, 0);
                    for (int k = 1; k < 9; ++k) {
                        best = mode == SlabMode::Mip ? std::max(best, vol.value(x, y, k))
                                                     : std::min(best, vol.value(x, y, k));
                    }
                    ASSERT_EQ(s->at(x, y), float(best)) << toString(mode) << " " << x << "," << y;
                }
        }
    }
}

TEST(Reslice, SlabMeanOfFieldConstantAlongNormalIsTheField) {
    Volume vol = noiseVolume({10, 8, 6});
    for (int k = 1; k < 6; ++k)
        for (int j = 0; j < 8; ++j)
            for (int i = 0; i < 10; ++i) vol.setValue(i, j, k, vol.value(i, j, 0));
    ResliceOptions o;
    o.slabThicknessMm = 4;
    o.slabMode = SlabMode::Mean;
    auto s = reslice(vol, *planeAtIndex(Orientation::Axial, vol.geometry(), 3), o);
    ASSERT_TRUE(s);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 10; ++x) ASSERT_NEAR(s->at(x, y), vol.value(x, y, 0), 1e-3);
}

TEST(Reslice, OutsidePixelsGetBackgroundAndMask) {
    const Volume vol = indexCodedVolume({8, 8, 8}, {1, 1, 1}, {0, 0, 0}, Mat3::identity());
    ResliceOptions o;
    o.width = 20;
    o.height = 20;
    o.background = -7;
    auto s = reslice(vol, *planeAtIndex(Orientation::Axial, vol.geometry(), 0), o);
    ASSERT_TRUE(s);
    EXPECT_FALSE(s->inside(0, 0));
    EXPECT_EQ(s->at(0, 0), -7.0f);
    EXPECT_TRUE(s->inside(10, 10));
    // Default background: the volume minimum.
    o.background.reset();
    auto t = reslice(vol, *planeAtIndex(Orientation::Axial, vol.geometry(), 0), o);
    ASSERT_TRUE(t);
    EXPECT_EQ(t->at(0, 0), 0.0f);
}

// The mask says "inside" exactly where the pixel's world point lies in the voxel box (index
// -0.5 .. n-0.5), checked independently per pixel away from the boundary itself.
TEST(Reslice, MaskMatchesTheVoxelBox) {
    const Volume vol = noiseVolume({30, 20, 12});
    const Affine3 toIndex = vol.indexFromWorld();
    auto plane = Plane::oblique({0.5, -0.4, 1}, vol.worldFromIndex().apply({14, 9, 6}));
    ASSERT_TRUE(plane);
    ResliceOptions o;
    o.width = 90;
    o.height = 80;
    o.pixelSpacingMm = 0.37;
    auto s = reslice(vol, *plane, o);
    ASSERT_TRUE(s);
    int in = 0, out = 0;
    for (int y = 0; y < s->height; ++y)
        for (int x = 0; x < s->width; ++x) {
            const Vec3d q = toIndex.apply(worldOfPixel(*s, x, y));
            double margin = 1e9;  // distance in voxels to the nearest box face (negative outside)
            for (int a = 0; a < 3; ++a) {
                const double n = double(vol.dims()[a]);
                margin = std::min({margin, q[a] + 0.5, n - 0.5 - q[a]});
            }
            if (std::abs(margin) < 1e-4)
                continue;
            ASSERT_EQ(s->inside(x, y), margin > 0) << x << "," << y;
            (margin > 0 ? in : out)++;
        }
    EXPECT_GT(in, 100);
    EXPECT_GT(out, 100);
}

TEST(Reslice, OneThreadAndManyThreadsGiveIdenticalBytes) {
    const Volume vol = noiseVolume({40, 30, 20});
    const Vec3d centre = vol.worldFromIndex().apply({20, 15, 10});
    auto plane = Plane::oblique({0.4, 0.3, 1}, centre);
    ASSERT_TRUE(plane);
    for (auto interp :
         {SliceInterpolation::Nearest, SliceInterpolation::Linear, SliceInterpolation::Cubic}) {
        ResliceOptions o;
        o.interpolation = interp;
        o.slabThicknessMm = interp == SliceInterpolation::Linear ? 5 : 0;
        o.threads = 1;
        auto a = reslice(vol, *plane, o);
        o.threads = 4;
        auto b = reslice(vol, *plane, o);
        ASSERT_TRUE(a && b);
        EXPECT_EQ(a->values, b->values);
        EXPECT_EQ(a->mask, b->mask);
    }
}

namespace {

struct MarkerStats {
    int count = 0;
    double meanX = 0, meanY = 0;
};

MarkerStats findValue(const SliceImage& s, double value) {
    MarkerStats m;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x)
            if (s.inside(x, y) && s.at(x, y) == float(value)) {
                ++m.count;
                m.meanX += x;
                m.meanY += y;
            }
    if (m.count) {
        m.meanX /= m.count;
        m.meanY /= m.count;
    }
    return m;
}

}  // namespace

// The phantom's left-ear bead must appear on the image's right in axial and coronal views
// (radiological convention); the superior block at the top of coronal and sagittal views; the
// nose bead at the top of the axial view and on the left of the sagittal view.
TEST(Reslice, PhantomMarkersAppearOnTheConventionalSides) {
    HeadPhantomOptions po;
    po.dims = {80, 96, 80};
    po.spacingMm = {2.4, 2.4, 2.4};
    auto vol = makeHeadPhantom(po);
    ASSERT_TRUE(vol);
    const PhantomMarkers m = headPhantomMarkers(po);
    ResliceOptions o;
    o.interpolation = SliceInterpolation::Nearest;

    auto axLeft =
        reslice(*vol, *planeAtPosition(Orientation::Axial, vol->geometry(), m.leftMm.z), o);
    ASSERT_TRUE(axLeft);
    const MarkerStats left = findValue(*axLeft, kPhantomLeftMarkerHu);
    ASSERT_GT(left.count, 0);
    EXPECT_GT(left.meanX, axLeft->width / 2.0);

    auto axNose =
        reslice(*vol, *planeAtPosition(Orientation::Axial, vol->geometry(), m.anteriorMm.z), o);
    ASSERT_TRUE(axNose);
    const MarkerStats nose = findValue(*axNose, kPhantomAnteriorMarkerHu);
    ASSERT_GT(nose.count, 0);
    EXPECT_LT(nose.meanY, axNose->height / 2.0);

    auto corTop =
        reslice(*vol, *planeAtPosition(Orientation::Coronal, vol->geometry(), m.superiorMm.y), o);
    ASSERT_TRUE(corTop);
    const MarkerStats top = findValue(*corTop, kPhantomSuperiorMarkerHu);
    ASSERT_GT(top.count, 0);
    EXPECT_LT(top.meanY, corTop->height / 2.0);

    auto corLeft =
        reslice(*vol, *planeAtPosition(Orientation::Coronal, vol->geometry(), m.leftMm.y), o);
    ASSERT_TRUE(corLeft);
    const MarkerStats cl = findValue(*corLeft, kPhantomLeftMarkerHu);
    ASSERT_GT(cl.count, 0);
    EXPECT_GT(cl.meanX, corLeft->width / 2.0);

    auto sagNose =
        reslice(*vol, *planeAtPosition(Orientation::Sagittal, vol->geometry(), m.anteriorMm.x), o);
    ASSERT_TRUE(sagNose);
    const MarkerStats sn = findValue(*sagNose, kPhantomAnteriorMarkerHu);
    ASSERT_GT(sn.count, 0);
    EXPECT_LT(sn.meanX, sagNose->width / 2.0);

    auto sagTop =
        reslice(*vol, *planeAtPosition(Orientation::Sagittal, vol->geometry(), m.superiorMm.x), o);
    ASSERT_TRUE(sagTop);
    const MarkerStats st = findValue(*sagTop, kPhantomSuperiorMarkerHu);
    ASSERT_GT(st.count, 0);
    EXPECT_LT(st.meanY, sagTop->height / 2.0);
}

TEST(Reslice, BadInputGivesInvalidArgument) {
    const Volume vol = indexCodedVolume({8, 8, 8}, {1, 1, 1}, {0, 0, 0}, Mat3::identity());
    const VolumeGeometry& g = vol.geometry();
    auto expectUsage = [](const Error& e) {
        EXPECT_EQ(e.code, ErrorCode::InvalidArgument) << e.describe();
        EXPECT_EQ(exitCodeFor(e.code), 1);
        EXPECT_FALSE(e.message.empty());
        EXPECT_EQ(e.message.find('\n'), std::string::npos);
    };
    expectUsage(planeAtIndex(Orientation::Axial, g, 8).error());
    expectUsage(planeAtIndex(Orientation::Axial, g, -1).error());
    expectUsage(planeAtIndex(Orientation::Oblique, g, 1).error());
    expectUsage(planeAtFraction(Orientation::Coronal, g, 1.5).error());
    expectUsage(planeAtPosition(Orientation::Sagittal, g, 100).error());
    expectUsage(Plane::oblique({0, 0, 0}, {1, 1, 1}).error());
    expectUsage(Plane::oblique({NAN, 0, 1}, {1, 1, 1}).error());
    expectUsage(Plane::oblique({0, 0, 1}, {INFINITY, 1, 1}).error());
    // A plane beyond the volume's top.
    auto far = Plane::oblique({0.1, 0, 1}, {4, 4, 50});
    ASSERT_TRUE(far);
    auto missed = reslice(vol, *far, {});
    ASSERT_FALSE(missed);
    expectUsage(missed.error());
    EXPECT_NE(missed.error().message.find("misses"), std::string::npos);
    // Absurd sizes are refused before allocating.
    ResliceOptions tiny;
    tiny.pixelSpacingMm = 1e-5;
    expectUsage(reslice(vol, *planeAtIndex(Orientation::Axial, g, 1), tiny).error());
    ResliceOptions half;
    half.width = 10;
    expectUsage(reslice(vol, *planeAtIndex(Orientation::Axial, g, 1), half).error());
    ResliceOptions negSlab;
    negSlab.slabThicknessMm = -1;
    expectUsage(reslice(vol, *planeAtIndex(Orientation::Axial, g, 1), negSlab).error());
}

TEST(Plane, StandardFramesAreRightHandedAndRadiological) {
    const Plane ax = Plane::standard(Orientation::Axial, {});
    EXPECT_EQ(ax.u, (Vec3d{1, 0, 0}));
    EXPECT_EQ(ax.v, (Vec3d{0, 1, 0}));
    EXPECT_EQ(ax.normal, (Vec3d{0, 0, 1}));
    const Plane cor = Plane::standard(Orientation::Coronal, {});
    EXPECT_EQ(cor.v, (Vec3d{0, 0, -1}));
    EXPECT_EQ(cor.normal, (Vec3d{0, 1, 0}));
    const Plane sag = Plane::standard(Orientation::Sagittal, {});
    EXPECT_EQ(sag.u, (Vec3d{0, 1, 0}));
    EXPECT_EQ(sag.normal, (Vec3d{-1, 0, 0}));
    // An oblique normal near -z is flipped to look like an axial image.
    auto ob = Plane::oblique({0.1, 0, -1}, {});
    ASSERT_TRUE(ob);
    EXPECT_GT(ob->normal.z, 0);
    EXPECT_GT(ob->u.x, 0.9);
    EXPECT_NEAR(dot(ob->u, ob->normal), 0, 1e-12);
    EXPECT_NEAR(length(cross(ob->u, ob->v) - ob->normal), 0, 1e-12);
}

}  // namespace lucent::mpr
