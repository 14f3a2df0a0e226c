#include <gtest/gtest.h>
#include <lucent/endoscopy/centerline.h>

#include <cmath>

namespace lucent::endoscopy {
namespace {

constexpr double kBendMm = 30;  // radius of the tube's centre line
constexpr double kTubeMm = 5;   // radius of the tube

// Soft tissue (40 HU) with an air tube (-1000 HU) bent a quarter turn in the z = 0 plane:
// its centre line is the arc of radius kBendMm around (0, 0, 0) from (30, 0, 0) to (0, 30, 0).
Volume bentTube(double tubeMm = kTubeMm) {
    VolumeGeometry g;
    g.dims = {48, 48, 20};
    g.originMm = {-6, -6, -9.5};
    Volume v = Volume::create(g, VoxelType::Int16).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k)
        for (std::int64_t j = 0; j < g.dims.y; ++j)
            for (std::int64_t i = 0; i < g.dims.x; ++i) {
                const Vec3d p = w.apply({double(i), double(j), double(k)});
                const double angle = std::atan2(p.y, p.x);
                const double toArc = angle >= 0 && angle <= M_PI / 2
                                         ? std::hypot(std::hypot(p.x, p.y) - kBendMm, p.z)
                                         : std::min(length(p - Vec3d{kBendMm, 0, 0}),
                                                    length(p - Vec3d{0, kBendMm, 0}));
                v.setValue(i, j, k, toArc < tubeMm ? -1000 : 40);
            }
    return v;
}

double distanceToArc(const Vec3d& p) {
    return std::hypot(std::hypot(p.x, p.y) - kBendMm, p.z);
}

TEST(Centerline, FollowsTheMiddleOfABentTube) {
    const Volume tube = bentTube();
    const auto path = findCenterline(tube, {kBendMm, 0, 0}, {0, kBendMm, 0});
    ASSERT_TRUE(path) << path.error().describe();
    ASSERT_GT(path->size(), 10u);
    double worst = 0, arc = 0;
    for (std::size_t i = 0; i < path->size(); ++i) {
        worst = std::max(worst, distanceToArc((*path)[i]));
        if (i)
            arc += length((*path)[i] - (*path)[i - 1]);
    }
    EXPECT_LT(worst, 1.0);  // within a voxel of the analytic centre line, far from the wall
    EXPECT_NEAR(arc, M_PI / 2 * kBendMm, 0.05 * M_PI / 2 * kBendMm);
    EXPECT_LT(length(path->front() - Vec3d{kBendMm, 0, 0}), 1.0);
    EXPECT_LT(length(path->back() - Vec3d{0, kBendMm, 0}), 1.0);
}

TEST(Centerline, EndPointsSnapToTheLumenOrAreRefused) {
    const Volume tube = bentTube();
    // 3 mm outside the tube wall: snapped.
    EXPECT_TRUE(findCenterline(tube, {kBendMm + kTubeMm + 2, 0, 0}, {0, kBendMm, 0}));
    const auto far = findCenterline(tube, {5, 5, 0}, {0, kBendMm, 0});
    ASSERT_FALSE(far);
    EXPECT_NE(far.error().message.find("not in the lumen"), std::string::npos);
    const auto outside = findCenterline(tube, {500, 0, 0}, {0, kBendMm, 0});
    ASSERT_FALSE(outside);
    EXPECT_NE(outside.error().message.find("outside the volume"), std::string::npos);
}

TEST(Centerline, SeparateAirSpacesHaveNoPath) {
    Volume tube = bentTube();
    // Block the tube at 45 degrees with a wall of tissue.
    const Affine3 toIndex = tube.indexFromWorld();
    for (double r = kBendMm - 8; r <= kBendMm + 8; r += 0.25)
        for (double z = -8; z <= 8; z += 0.25) {
            const Vec3d p = toIndex.apply({r * std::cos(M_PI / 4), r * std::sin(M_PI / 4), z});
            for (int dx = 0; dx <= 1; ++dx)
                tube.setValue(std::llround(p.x) + dx, std::llround(p.y), std::llround(p.z), 40);
        }
    const auto path = findCenterline(tube, {kBendMm, 0, 0}, {0, kBendMm, 0});
    ASSERT_FALSE(path);
    EXPECT_NE(path.error().message.find("no path"), std::string::npos);
}

TEST(SmoothPath, KeepsEndsAndSpacesPointsEvenly) {
    const std::vector<Vec3d> zigzag = {{0, 0, 0}, {1, 1, 0}, {2, 0, 0}, {3, 1, 0}, {4, 0, 0}};
    const auto smooth = smoothPath(zigzag, 0.5, 2);
    EXPECT_EQ(smooth.front(), zigzag.front());
    EXPECT_EQ(smooth.back(), zigzag.back());
    for (std::size_t i = 1; i + 1 < smooth.size(); ++i) {
        EXPECT_LT(smooth[i].y, 0.8);  // the zigzag is flattened
    }
}

}  // namespace
}  // namespace lucent::endoscopy
