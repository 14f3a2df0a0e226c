#include <gtest/gtest.h>
#include <lucent/segment/label_map.h>
#include <support/label_fixtures.h>

namespace lucent::segment {
namespace {

VolumeGeometry smallGrid() {
    VolumeGeometry g;
    g.dims = {4, 3, 2};
    return g;
}

TEST(LabelMap, ListsThePresentLabelsAndCountsVoxels) {
    Volume v = Volume::create(smallGrid(), VoxelType::UInt8).value();
    v.setValue(0, 0, 0, 3);
    v.setValue(1, 0, 0, 3);
    v.setValue(3, 2, 1, 9);
    const auto map = LabelMap::fromVolume(std::move(v));
    ASSERT_TRUE(map) << map.error().describe();
    EXPECT_EQ(map->labels(), (std::vector<int>{3, 9}));
    const auto counts = map->voxelCounts();
    ASSERT_EQ(counts.size(), 10u);
    EXPECT_EQ(counts[0], 21);
    EXPECT_EQ(counts[3], 2);
    EXPECT_EQ(counts[9], 1);
}

TEST(LabelMap, RefusesNonIntegerAndNegativeValues) {
    Volume f = Volume::create(smallGrid(), VoxelType::Float32).value();
    f.setValue(2, 1, 0, 0.37);
    const auto fromFloat = LabelMap::fromVolume(std::move(f), "t-map.nii");
    ASSERT_FALSE(fromFloat);
    EXPECT_EQ(fromFloat.error().code, ErrorCode::InvalidFormat);
    EXPECT_NE(fromFloat.error().message.find("(2, 1, 0)"), std::string::npos);
    EXPECT_NE(fromFloat.error().describe().find("t-map.nii"), std::string::npos);

    Volume s = Volume::create(smallGrid(), VoxelType::Int16).value();
    s.setValue(0, 0, 1, -4);
    EXPECT_FALSE(LabelMap::fromVolume(std::move(s)));

    Volume integral = Volume::create(smallGrid(), VoxelType::Float32).value();
    integral.setValue(0, 0, 0, 12);
    const auto ok = LabelMap::fromVolume(std::move(integral));
    ASSERT_TRUE(ok);
    EXPECT_EQ(ok->labels(), std::vector<int>{12});
}

TEST(LabelMap, LooksUpTheNearestVoxelInItsOwnRotatedGrid) {
    const Vec3d centre{10, 20, -30};
    const auto grid = test::rotatedGrid(centre, 8, {0.8, 1.0, 1.3}, 40);
    const auto map = LabelMap::fromVolume(test::ballLabels(grid, centre, 5, 4)).value();
    EXPECT_EQ(map.labelAt(centre), 4);
    EXPECT_EQ(map.labelAt(centre + Vec3d{0, 0, 4}), 4);
    EXPECT_EQ(map.labelAt(centre + Vec3d{0, 6.5, 0}), 0);
    EXPECT_EQ(map.labelAt(centre + Vec3d{100, 0, 0}), 0);  // outside the grid
    EXPECT_TRUE(overlaps(grid, test::rotatedGrid(centre + Vec3d{10, 0, 0}, 8, {1, 1, 1}, 0)));
}

}  // namespace
}  // namespace lucent::segment
