#include <gtest/gtest.h>
#include <lucent/endoscopy/distance_map.h>

#include <cmath>
#include <random>

namespace lucent::endoscopy {
namespace {

// Brute force: the distance from every inside voxel to the nearest outside voxel.
TEST(DistanceMap, MatchesBruteForceWithAnisotropicSpacing) {
    const Vec3i d{13, 9, 7};
    const Vec3d s{0.7, 1.3, 2.1};
    std::mt19937 random(7);
    std::vector<std::uint8_t> inside(std::size_t(d.x * d.y * d.z));
    for (auto& v : inside) v = random() % 5 != 0;  // mostly inside, scattered outside voxels
    const auto fast = distanceToOutsideMm(inside, d, s, 3);
    for (std::int64_t k = 0; k < d.z; ++k)
        for (std::int64_t j = 0; j < d.y; ++j)
            for (std::int64_t i = 0; i < d.x; ++i) {
                double best = INFINITY;
                for (std::int64_t c = 0; c < d.z; ++c)
                    for (std::int64_t b = 0; b < d.y; ++b)
                        for (std::int64_t a = 0; a < d.x; ++a) {
                            if (inside[std::size_t(a + d.x * (b + d.y * c))])
                                continue;
                            best = std::min(
                                best, length(cwiseMul(toDouble(Vec3i{a - i, b - j, c - k}), s)));
                        }
                const std::size_t n = std::size_t(i + d.x * (j + d.y * k));
                ASSERT_NEAR(fast[n], inside[n] ? best : 0.0, 1e-4) << i << "," << j << "," << k;
            }
}

TEST(DistanceMap, NoOutsideVoxelIsInfinitelyFar) {
    const std::vector<std::uint8_t> inside(8, 1);
    for (const float v : distanceToOutsideMm(inside, {2, 2, 2}, {1, 1, 1})) {
        EXPECT_TRUE(std::isinf(v));
    }
}

}  // namespace
}  // namespace lucent::endoscopy
