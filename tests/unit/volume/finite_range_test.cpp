// Volume::range over finite values only (issue 12, item 12): NaN and +-inf voxels used to make
// the range, and so the slice background, infinite.
#include <gtest/gtest.h>
#include <lucent/volume/volume.h>

#include <cmath>
#include <limits>

namespace lucent {

TEST(FiniteRange, NanAndInfinityAreIgnored) {
    VolumeGeometry g;
    g.dims = {4, 1, 1};
    Volume v = Volume::create(g, VoxelType::Float32).value();
    auto voxels = v.voxels<float>();
    voxels[0] = -std::numeric_limits<float>::infinity();
    voxels[1] = 3;
    voxels[2] = std::numeric_limits<float>::quiet_NaN();
    voxels[3] = std::numeric_limits<float>::infinity();
    EXPECT_EQ(v.range().min, 3);
    EXPECT_EQ(v.range().max, 3);
    voxels[0] = -2;
    EXPECT_EQ(v.range().min, -2);
    const Histogram h = v.histogram(4);
    std::int64_t counted = 0;
    for (auto c : h.counts) counted += c;
    EXPECT_EQ(counted, 2);  // -2 and 3; the infinities have no bin
}

TEST(FiniteRange, NoFiniteVoxelGivesZeroRange) {
    VolumeGeometry g;
    g.dims = {2, 1, 1};
    Volume v = Volume::create(g, VoxelType::Float32).value();
    v.voxels<float>()[0] = std::numeric_limits<float>::quiet_NaN();
    v.voxels<float>()[1] = std::numeric_limits<float>::infinity();
    EXPECT_EQ(v.range().min, 0);
    EXPECT_EQ(v.range().max, 0);
}

}  // namespace lucent
