// Volume::setGeometry (issue 13): it checked only the voxel count, so 2x3x4 could become
// 4x3x2 (re-indexing every voxel) and a zero or NaN spacing went in unchecked.
#include <gtest/gtest.h>
#include <lucent/volume/volume.h>

#include <cmath>
#include <limits>

namespace lucent {
namespace {

Volume makeVolume() {
    VolumeGeometry g;
    g.dims = {2, 3, 4};
    return Volume::create(g, VoxelType::UInt8).value();
}

TEST(SetGeometry, NewSpacingAndOriginAreTaken) {
    Volume v = makeVolume();
    VolumeGeometry g = v.geometry();
    g.spacingMm = {0.5, 0.75, 2};
    g.originMm = {-10, 20, 30};
    ASSERT_TRUE(v.setGeometry(g));
    EXPECT_EQ(v.spacingMm(), (Vec3d{0.5, 0.75, 2}));
    EXPECT_EQ(v.originMm(), (Vec3d{-10, 20, 30}));
}

TEST(SetGeometry, SameVoxelCountInAnotherShapeIsRefused) {
    Volume v = makeVolume();
    VolumeGeometry g = v.geometry();
    g.dims = {4, 3, 2};
    auto r = v.setGeometry(g);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(r.error().message.find("4x3x2"), std::string::npos) << r.error().message;
    EXPECT_EQ(v.dims(), (Vec3i{2, 3, 4}));
}

TEST(SetGeometry, InvalidGeometryIsRefusedAndLeavesTheVolumeUnchanged) {
    Volume v = makeVolume();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const Vec3d& spacing : {Vec3d{0, 1, 1}, Vec3d{1, -1, 1}, Vec3d{1, 1, nan}}) {
        VolumeGeometry g = v.geometry();
        g.spacingMm = spacing;
        auto r = v.setGeometry(g);
        ASSERT_FALSE(r);
        EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
        EXPECT_NE(r.error().message.find("spacing"), std::string::npos) << r.error().message;
    }
    VolumeGeometry singular = v.geometry();
    singular.direction = Mat3::fromColumns({1, 0, 0}, {1, 0, 0}, {0, 0, 1});
    EXPECT_FALSE(v.setGeometry(singular));
    EXPECT_EQ(v.spacingMm(), (Vec3d{1, 1, 1}));
    EXPECT_EQ(v.direction(), Mat3());
}

}  // namespace
}  // namespace lucent
