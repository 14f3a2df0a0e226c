#include <gtest/gtest.h>
#include <lucent/overlay/default_style.h>

#include <cmath>
#include <limits>

namespace lucent::overlay {
namespace {

Volume grid(VoxelType type) {
    VolumeGeometry g;
    g.dims = {20, 20, 20};
    return Volume::create(g, type).value();
}

// Voxels 1..n (in linear order) get the values 1..n times `sign`, the rest stay 0.
void ramp(Volume& v, int n, double sign) {
    for (int m = 0; m < n; ++m) v.setValue(m % 20, (m / 20) % 20, m / 400, sign * (m + 1));
}

TEST(DefaultStyle, PositiveMapIsHotFromFortyPercentOfTheRobustTop) {
    Volume v = grid(VoxelType::Float32);
    ramp(v, 1000, 1);
    const OverlayStyle s = defaultStyleFor(v);
    EXPECT_EQ(s.colormap, Colormap::Hot);
    // 99.5 % of the 1000 non-zero voxels are <= 995 (zeros do not count); to a 1/4096 bin.
    EXPECT_NEAR(s.high, 995, 1000.0 / 4096 + 1e-9);
    EXPECT_NEAR(s.low, 0.4 * s.high, 1e-12);
    EXPECT_TRUE(validate(s));
}

TEST(DefaultStyle, AFewOutliersDoNotSetTheRange) {
    Volume v = grid(VoxelType::Float32);
    for (int m = 0; m < 2000; ++m) v.setValue(m % 20, (m / 20) % 20, m / 400, 5);
    v.setValue(19, 19, 19, 1e6);  // one hot voxel
    const OverlayStyle s = defaultStyleFor(v);
    EXPECT_LT(s.high, 1e6 / 4096 * 2);  // the bin of 5, not the outlier
    EXPECT_GE(s.high, 5);
}

TEST(DefaultStyle, SignedStatisticIsTwoSided) {
    Volume v = grid(VoxelType::Float32);
    ramp(v, 1000, 1);
    v.setValue(10, 10, 10, -3);
    const OverlayStyle s = defaultStyleFor(v);
    EXPECT_EQ(s.colormap, Colormap::TwoSided);
    EXPECT_GE(s.low, 0);
    EXPECT_TRUE(validate(s));
}

TEST(DefaultStyle, NegativeOnlyMapUsesMagnitudes) {
    Volume v = grid(VoxelType::Int16);
    ramp(v, 1000, -1);
    const OverlayStyle s = defaultStyleFor(v);
    EXPECT_EQ(s.colormap, Colormap::Hot);
    EXPECT_NEAR(s.high, 995, 1);
}

TEST(DefaultStyle, EmptyOrNonFiniteMapsStillValidate) {
    Volume zeros = grid(VoxelType::UInt8);
    EXPECT_TRUE(validate(defaultStyleFor(zeros)));
    Volume nans = grid(VoxelType::Float32);
    for (int m = 0; m < 100; ++m)
        nans.setValue(m % 20, m / 20, 0, std::numeric_limits<double>::quiet_NaN());
    nans.setValue(0, 10, 0, 7);
    const OverlayStyle s = defaultStyleFor(nans);
    EXPECT_TRUE(validate(s));
    EXPECT_NEAR(s.high, 7, 1e-9);
}

}  // namespace
}  // namespace lucent::overlay
