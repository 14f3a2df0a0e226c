#include <gtest/gtest.h>
#include <lucent/segment/statistics.h>
#include <support/label_fixtures.h>

#include <cmath>

namespace lucent::segment {
namespace {

constexpr double kRadius = 12.0;
const Vec3d kCentre{5, -3, 8};

// Anatomy whose value is the world x coordinate (mm), on an axis-aligned 0.5 mm grid.
Volume xRampAnatomy() {
    VolumeGeometry g;
    g.dims = {81, 81, 81};
    g.spacingMm = {0.5, 0.5, 0.5};
    g.originMm = kCentre - Vec3d{20, 20, 20};
    Volume v = Volume::create(g, VoxelType::Float32).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k)
        for (std::int64_t j = 0; j < g.dims.y; ++j)
            for (std::int64_t i = 0; i < g.dims.x; ++i)
                v.setValue(i, j, k, w.apply({double(i), double(j), double(k)}).x);
    return v;
}

LabelMap rotatedBall() {
    const auto grid = test::rotatedGrid(kCentre, 16, {0.7, 0.9, 1.1}, 30);
    return LabelMap::fromVolume(test::ballLabels(grid, kCentre, kRadius, 7)).value();
}

TEST(SegmentStatistics, BallInARotatedGridMatchesTheAnalyticVolumeAndMoments) {
    const Volume anatomy = xRampAnatomy();
    const LabelMap labels = rotatedBall();
    ColorTable table;
    table.set(7, {"tumour", {1, 0, 0}, 1, true});

    const auto stats = computeStatistics(anatomy, labels, table);
    ASSERT_TRUE(stats) << stats.error().describe();
    ASSERT_EQ(stats->size(), 1u);
    const SegmentStatistics& s = stats->front();
    EXPECT_EQ(s.label, 7);
    EXPECT_EQ(s.name, "tumour");

    const double ballMl = 4.0 / 3.0 * M_PI * std::pow(kRadius, 3) / 1000.0;
    EXPECT_NEAR(s.volumeMl, ballMl, 0.02 * ballMl);  // voxelised sphere: ~1 % at this size
    // Over a ball, x has mean centre.x, extremes centre.x -+ R and variance R^2 / 5.
    EXPECT_NEAR(s.mean, kCentre.x, 0.05);
    EXPECT_NEAR(s.min, kCentre.x - kRadius, 1.0);
    EXPECT_NEAR(s.max, kCentre.x + kRadius, 1.0);
    EXPECT_NEAR(s.stdDev, kRadius / std::sqrt(5.0), 0.02 * kRadius / std::sqrt(5.0));
    // The anatomy's voxels inside the ball measure the same volume on its own grid.
    EXPECT_NEAR(double(s.anatomyVoxels) * 0.125 / 1000.0, ballMl, 0.02 * ballMl);
}

TEST(SegmentStatistics, IdenticalForAnyThreadCount) {
    const Volume anatomy = xRampAnatomy();
    const LabelMap labels = rotatedBall();
    const auto one = computeStatistics(anatomy, labels, {}, {}, 1).value();
    const auto two = computeStatistics(anatomy, labels, {}, {}, 2).value();
    const auto five = computeStatistics(anatomy, labels, {}, {}, 5).value();
    ASSERT_EQ(one.size(), 1u);
    for (const auto* other : {&two, &five}) {
        EXPECT_EQ(one[0].mean, (*other)[0].mean);
        EXPECT_EQ(one[0].stdDev, (*other)[0].stdDev);
        EXPECT_EQ(one[0].anatomyVoxels, (*other)[0].anatomyVoxels);
    }
    EXPECT_EQ(one[0].name, "Segment 7");  // no table entry: the default name
}

TEST(SegmentStatistics, LabelOutsideTheAnatomyHasNoValues) {
    const Volume anatomy = xRampAnatomy();
    const Vec3d far = kCentre + Vec3d{200, 0, 0};
    const auto grid = test::rotatedGrid(far, 10, {1, 1, 1}, 0);
    const LabelMap labels = LabelMap::fromVolume(test::ballLabels(grid, far, 5, 2)).value();
    EXPECT_FALSE(overlaps(anatomy.geometry(), labels.geometry()));
    const auto stats = computeStatistics(anatomy, labels, {}).value();
    ASSERT_EQ(stats.size(), 1u);
    EXPECT_GT(stats[0].voxels, 0);
    EXPECT_EQ(stats[0].anatomyVoxels, 0);
    EXPECT_TRUE(std::isnan(stats[0].mean));
}

TEST(SegmentStatistics, CancelledByTheProgressCallback) {
    const auto stats =
        computeStatistics(xRampAnatomy(), rotatedBall(), {}, [](double) { return false; });
    ASSERT_FALSE(stats);
    EXPECT_EQ(stats.error().code, ErrorCode::Cancelled);
}

}  // namespace
}  // namespace lucent::segment
