// Reslicing limits and non-finite values (issue 12, items 5 and 12).
#include <gtest/gtest.h>
#include <lucent/mpr/plane.h>
#include <lucent/mpr/reslice.h>
#include <lucent/mpr/window_level.h>

#include <cmath>
#include <limits>

namespace lucent::mpr {

TEST(MprBounds, NanIsBlackAndInfinitiesAreTheWindowEnds) {
    const WindowLevel wl{100, 50};
    EXPECT_EQ(applyWindow(std::numeric_limits<double>::quiet_NaN(), wl), 0);
    EXPECT_EQ(applyWindow(std::numeric_limits<double>::infinity(), wl), 255);
    EXPECT_EQ(applyWindow(-std::numeric_limits<double>::infinity(), wl), 0);
}

TEST(MprBounds, SliceOfAVolumeWithNanAndInfinityWorks) {
    VolumeGeometry g;
    g.dims = {4, 4, 3};
    Volume v = Volume::create(g, VoxelType::Float32).value();
    auto voxels = v.voxels<float>();
    for (std::size_t i = 0; i < voxels.size(); ++i) voxels[i] = float(i);
    voxels[16] = std::numeric_limits<float>::quiet_NaN();
    voxels[17] = std::numeric_limits<float>::infinity();
    voxels[0] = -std::numeric_limits<float>::infinity();
    auto plane = planeAtIndex(Orientation::Axial, v.geometry(), 1);
    ASSERT_TRUE(plane);
    auto image = reslice(v, *plane, {});
    ASSERT_TRUE(image) << image.error().describe();
    EXPECT_TRUE(std::isfinite(image->background));
}

TEST(MprBounds, ASlabOfTooManySamplesIsRefused) {
    // The slab step follows the smallest spacing (0.01 mm) while the slab crosses 4 mm voxels:
    // 8e5 steps for each of 2000x4 pixels.
    VolumeGeometry g;
    g.dims = {1000, 2000, 4};
    g.spacingMm = {4, 0.01, 0.01};
    Volume v = Volume::create(g, VoxelType::UInt8).value();
    auto plane = planeAtFraction(Orientation::Sagittal, v.geometry(), 0.5);
    ASSERT_TRUE(plane);
    ResliceOptions o;
    o.slabThicknessMm = 4000;
    auto image = reslice(v, *plane, o);
    ASSERT_FALSE(image);
    EXPECT_EQ(image.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(image.error().message.find("slab"), std::string::npos) << image.error().message;
}

}  // namespace lucent::mpr
