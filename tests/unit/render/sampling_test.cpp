#include <gtest/gtest.h>
#include <lucent/volume/min_max_grid.h>
#include <lucent/volume/sampling.h>

#include <array>
#include <cstdint>
#include <vector>

#include "render_test_util.h"

namespace lucent {
namespace {

using render::testutil::makeVolume;

double linearField(const Vec3d& p) {
    return 1.0 * p.x + 2.0 * p.y + 3.0 * p.z + 5.0;
}

TEST(Sampling, TrilinearOfALinearFieldIsExact) {
    VolumeGeometry g;
    g.dims = {7, 8, 9};
    g.spacingMm = {0.5, 1.0, 2.0};
    g.originMm = {-3, 4, 10};
    auto v = makeVolume(g, linearField);
    const Affine3 w = g.worldFromIndex();
    for (Vec3d p : {Vec3d{1.25, 2.5, 3.75}, Vec3d{0.1, 6.9, 7.99}, Vec3d{5.5, 0.5, 0.0}}) {
        EXPECT_NEAR(sampleVolume(*v, p, Interpolation::Trilinear), linearField(w.apply(p)), 1e-4);
    }
    // Nearest picks the closest voxel centre.
    EXPECT_NEAR(sampleVolume(*v, {1.4, 2.6, 3.2}, Interpolation::Nearest),
                linearField(w.apply({1, 3, 3})), 1e-4);
}

TEST(Sampling, GradientOfALinearFieldIsExactWithAnisotropicSpacing) {
    VolumeGeometry g;
    g.dims = {10, 12, 14};
    g.spacingMm = {0.5, 1.0, 2.0};
    auto v = makeVolume(g, linearField);
    for (Vec3d p : {Vec3d{4.3, 5.5, 6.1}, Vec3d{2, 3, 4}, Vec3d{7.9, 9.2, 11.5}}) {
        const Vec3d grad = gradientWorld(*v, p);
        EXPECT_NEAR(grad.x, 1.0, 1e-4);
        EXPECT_NEAR(grad.y, 2.0, 1e-4);
        EXPECT_NEAR(grad.z, 3.0, 1e-4);
    }
}

TEST(Sampling, GradientIsInWorldSpaceForPermutedFlippedAxes) {
    VolumeGeometry g;
    g.dims = {10, 12, 14};
    g.spacingMm = {0.7, 1.3, 2.0};
    // i -> -y, j -> +z, k -> +x.
    g.direction = Mat3::fromColumns({0, -1, 0}, {0, 0, 1}, {1, 0, 0});
    g.originMm = {5, 20, -7};
    auto v = makeVolume(g, linearField);
    const Vec3d grad = gradientWorld(*v, {5.2, 6.3, 7.4});
    EXPECT_NEAR(grad.x, 1.0, 1e-4);
    EXPECT_NEAR(grad.y, 2.0, 1e-4);
    EXPECT_NEAR(grad.z, 3.0, 1e-4);
}

TEST(MinMaxGrid, BricksBoundEveryVoxelTheyCover) {
    VolumeGeometry g;
    g.dims = {19, 9, 17};
    auto v = makeVolume(g, [](const Vec3d& p) { return std::sin(p.x * 0.7) * 100 + p.y * p.z; });
    // Cubic bricks and bricks of a different edge per axis (as for anisotropic spacing).
    for (const Vec3i size : {Vec3i{8, 8, 8}, Vec3i{8, 4, 2}}) {
        const MinMaxGrid grid = MinMaxGrid::build(*v, size, 2);
        const Vec3i nb = grid.brickDims();
        EXPECT_EQ(nb, (Vec3i{(19 + size.x - 1) / size.x, (9 + size.y - 1) / size.y,
                             (17 + size.z - 1) / size.z}));
        // Voxel i belongs to brick i/size and, on a brick border, also to the one before.
        auto owners = [](std::int64_t i, std::int64_t s, std::int64_t n) {
            const std::int64_t b = std::min(i / s, n - 1);
            return std::array<std::int64_t, 2>{
                b, (i % s == 0 && i > 0) ? std::min(i / s - 1, n - 1) : b};
        };
        for (std::int64_t k = 0; k < g.dims.z; ++k) {
            for (std::int64_t j = 0; j < g.dims.y; ++j) {
                for (std::int64_t i = 0; i < g.dims.x; ++i) {
                    const double val = v->value(i, j, k);
                    for (std::int64_t bx : owners(i, size.x, nb.x)) {
                        for (std::int64_t by : owners(j, size.y, nb.y)) {
                            for (std::int64_t bz : owners(k, size.z, nb.z)) {
                                const auto b = grid.brickIndex(bx, by, bz);
                                ASSERT_LE(grid.minValue(b), float(val))
                                    << size.x << "x" << size.y << "x" << size.z;
                                ASSERT_GE(grid.maxValue(b), float(val))
                                    << size.x << "x" << size.y << "x" << size.z;
                            }
                        }
                    }
                }
            }
        }
    }
}

// The renderer's shared-weight gradient against the six-trilinear central differences (the
// oracle), on int16 noise, interior and border cells, in float: equal within float rounding.
TEST(Sampling, SharedWeightGradientMatchesSixTrilinearDifferences) {
    const Vec3i dims{13, 11, 9};
    std::vector<std::int16_t> data(std::size_t(dims.x * dims.y * dims.z));
    std::uint32_t s = 12345;
    for (auto& x : data) {
        s = s * 1664525u + 1013904223u;
        x = static_cast<std::int16_t>(int(s >> 20) - 2048);
    }
    const GridSampler<std::int16_t, float> fast(data.data(), dims);
    const GridSampler<std::int16_t, double> exact(data.data(), dims);
    std::uint32_t r = 777;
    auto uniform = [&](double hi) {
        r = r * 1664525u + 1013904223u;
        return hi * double(r >> 8) / 16777216.0;
    };
    for (int n = 0; n < 2000; ++n) {
        const float x = float(uniform(double(dims.x - 1))), y = float(uniform(double(dims.y - 1))),
                    z = float(uniform(double(dims.z - 1)));
        const Vec3<float> a = fast.gradientIndexShared(x, y, z);
        const Vec3<double> b = exact.gradientIndex(x, y, z);
        // Differences reach 4096: allow 1e-6 of that (about 8 float ulps).
        EXPECT_NEAR(a.x, b.x, 4096 * 1e-6) << x << "," << y << "," << z;
        EXPECT_NEAR(a.y, b.y, 4096 * 1e-6) << x << "," << y << "," << z;
        EXPECT_NEAR(a.z, b.z, 4096 * 1e-6) << x << "," << y << "," << z;
    }
}

}  // namespace
}  // namespace lucent
