#include <gtest/gtest.h>
#include <lucent/segment/label_mesh.h>
#include <support/label_fixtures.h>

#include <cmath>

namespace lucent::segment {
namespace {

TEST(LabelMesh, BallInARotatedGridIsAClosedSphereOfTheRightSizeAndPlace) {
    const Vec3d centre{-20, 35, 12};
    const double radius = 10;
    const auto grid = test::rotatedGrid(centre, 14, {0.6, 0.8, 1.0}, 35);
    const auto labels = LabelMap::fromVolume(test::ballLabels(grid, centre, radius, 5)).value();
    const auto boxes = labelBoxes(labels);
    ASSERT_EQ(boxes.size(), 1u);
    const auto mesh = extractLabelMesh(labels, 5, boxes.at(5), {});
    ASSERT_TRUE(mesh) << mesh.error().describe();

    const auto metrics = surface::measureMesh(*mesh);
    EXPECT_TRUE(metrics.closed);
    const double ballMm3 = 4.0 / 3.0 * M_PI * std::pow(radius, 3);
    EXPECT_NEAR(std::fabs(metrics.volumeMm3), ballMm3, 0.025 * ballMm3);  // measured: 1.6 % smaller
    // In world space, on the sphere to within a voxel: the rotated grid was undone.
    double worst = 0;
    for (const Vec3f& p : mesh->positions) {
        const double r = length(Vec3d{p.x, p.y, p.z} - centre);
        worst = std::max(worst, std::fabs(r - radius));
    }
    EXPECT_LT(worst, 0.6);  // measured: 0.49 mm
}

TEST(LabelMesh, ASingleVoxelLabelKeepsItsVoxelSurface) {
    VolumeGeometry g;
    g.dims = {5, 5, 5};
    Volume v = Volume::create(g, VoxelType::UInt8).value();
    v.setValue(2, 2, 2, 1);
    const auto labels = LabelMap::fromVolume(std::move(v)).value();
    const auto mesh = extractLabelMesh(labels, 1, labelBoxes(labels).at(1), {});
    ASSERT_TRUE(mesh) << mesh.error().describe();
    EXPECT_TRUE(surface::measureMesh(*mesh).closed);
    EXPECT_GT(mesh->triangleCount(), 0u);
}

TEST(LabelMesh, RefusesAbsentLabelsAndBadOptions) {
    VolumeGeometry g;
    g.dims = {4, 4, 4};
    Volume v = Volume::create(g, VoxelType::UInt8).value();
    v.setValue(1, 1, 1, 2);
    const auto labels = LabelMap::fromVolume(std::move(v)).value();
    const IndexBox box = labelBoxes(labels).at(2);
    EXPECT_FALSE(extractLabelMesh(labels, 3, box, {}));
    LabelMeshOptions bad;
    bad.blurVoxels = std::nan("");
    EXPECT_FALSE(extractLabelMesh(labels, 2, box, bad));
    LabelMeshOptions tiny;
    tiny.maxBytes = 16;
    const auto refused = extractLabelMesh(labels, 2, box, tiny);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().code, ErrorCode::TooLarge);
}

}  // namespace
}  // namespace lucent::segment
