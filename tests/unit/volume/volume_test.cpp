#include <gtest/gtest.h>
#include <lucent/volume/volume.h>

#include <cmath>

namespace lucent {

TEST(VolumeGeometry, WorldFromIndexUsesSpacingDirectionAndOrigin) {
    VolumeGeometry g;
    g.dims = {4, 5, 6};
    g.spacingMm = {0.5, 2, 3};
    g.originMm = {10, 20, 30};
    // i axis to patient right (-x), j to anterior (-y), k to superior: "RAS".
    g.direction = Mat3::fromColumns({-1, 0, 0}, {0, -1, 0}, {0, 0, 1});
    Vec3d w = g.worldFromIndex().apply({2, 1, 1});
    EXPECT_DOUBLE_EQ(w.x, 10 - 1.0);
    EXPECT_DOUBLE_EQ(w.y, 20 - 2.0);
    EXPECT_DOUBLE_EQ(w.z, 30 + 3.0);
    Vec3d back = g.indexFromWorld().apply(w);
    EXPECT_NEAR(back.x, 2, 1e-12);
    EXPECT_NEAR(back.y, 1, 1e-12);
    EXPECT_NEAR(back.z, 1, 1e-12);
    EXPECT_EQ(g.orientationCode(), "RAS");
}

TEST(VolumeGeometry, RejectsBadSpacingAndSingularDirection) {
    VolumeGeometry g;
    g.dims = {2, 2, 2};
    g.spacingMm = {1, 0, 1};
    EXPECT_FALSE(g.validate());
    g.spacingMm = {1, std::nan(""), 1};
    EXPECT_FALSE(g.validate());
    g.spacingMm = {1, 1, 1};
    g.direction = Mat3::fromColumns({1, 0, 0}, {1, 0, 0}, {0, 0, 1});
    EXPECT_FALSE(g.validate());
}

TEST(Volume, RefusesAbsurdSizeBeforeAllocating) {
    VolumeGeometry g;
    g.dims = {1 << 20, 1 << 20, 1 << 20};
    auto v = Volume::create(g, VoxelType::Float32);
    ASSERT_FALSE(v);
    EXPECT_EQ(v.error().code, ErrorCode::TooLarge);
}

TEST(Volume, RangeAndHistogram) {
    VolumeGeometry g;
    g.dims = {3, 2, 1};
    auto v = Volume::create(g, VoxelType::Int16);
    ASSERT_TRUE(v);
    auto s = v->voxels<std::int16_t>();
    const std::int16_t values[] = {-1000, 0, 40, 40, 1000, 2000};
    std::copy(std::begin(values), std::end(values), s.begin());
    EXPECT_EQ(v->range().min, -1000);
    EXPECT_EQ(v->range().max, 2000);
    EXPECT_EQ(v->value(1, 1, 0), 1000);
    Histogram h = v->histogram(3);  // bins of 1000 HU: [-1000,0) [0,1000) [1000,2000]
    EXPECT_EQ(h.counts[0], 1u);
    EXPECT_EQ(h.counts[1], 3u);
    EXPECT_EQ(h.counts[2], 2u);
}

}  // namespace lucent
