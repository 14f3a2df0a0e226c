// Delta and ratio tracking against closed forms: Beer-Lambert through a homogeneous slab, and
// the transmittance of a heterogeneous medium by fine ray marching (an independent quadrature).
#include "cinematic/tracking.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cinematic/medium.h"

namespace lucent::cinematic {
namespace {

// A uint8 volume, 1 mm voxels, value(i, j, k) from fn.
template <class Fn>
Volume makeVolume(const Vec3i& dims, Fn fn) {
    VolumeGeometry g;
    g.dims = dims;
    auto v = Volume::create(g, VoxelType::UInt8);
    EXPECT_TRUE(v);
    for (std::int64_t k = 0; k < dims.z; ++k)
        for (std::int64_t j = 0; j < dims.y; ++j)
            for (std::int64_t i = 0; i < dims.x; ++i) v->setValue(i, j, k, fn(i, j, k));
    return std::move(*v);
}

// Opacity rising linearly from 0 at value 0 to `top` at 255, per 1 mm.
transfer::Appearance ramp(double top) {
    transfer::Appearance a;
    a.scalarOpacity = transfer::PiecewiseFunction({{0, 0}, {255, top}});
    a.color = transfer::ColorTransferFunction({{0, 1, 1, 1}, {255, 1, 1, 1}});
    a.referenceStepMm = 1;
    return a;
}

struct Fixture {
    Volume volume;
    MediumTables tables;
    MinMaxGrid grid;
    Medium<std::uint8_t> medium;
    Fixture(Volume v, const transfer::Appearance& a)
        : volume(std::move(v)),
          tables(a, {0, 255}, 1.0),
          grid(MinMaxGrid::build(volume, 8)),
          medium(volume, tables, grid, 1.0, nullptr) {}
};

TEST(CinematicTracking, HomogeneousSlabFollowsBeerLambert) {
    // Value 255 everywhere: opacity 0.05 per mm, sigma = -ln(0.95) per mm, along 40 mm of z.
    Fixture f(makeVolume({12, 12, 41}, [](auto, auto, auto) { return 255.0; }), ramp(0.05));
    const double sigma = -std::log(0.95), length = 40.0;
    const double expected = std::exp(-sigma * length);  // 0.1285
    const IndexRay ray{{5.5, 5.5, 0}, {0, 0, 1}};
    const int n = 40000;
    int escaped = 0;
    double ratioSum = 0;
    std::int64_t collisions = 0;
    for (int i = 0; i < n; ++i) {
        PathRandom rng(7, std::uint64_t(i), 0);
        double s = 0;
        float value = 0;
        if (!deltaTrack(f.medium, ray, 0, length, rng, s, value, collisions))
            ++escaped;
        ratioSum += ratioTrack(f.medium, ray, 0, length, rng, collisions);
    }
    const double p = double(escaped) / n;
    const double sd = std::sqrt(expected * (1 - expected) / n);
    EXPECT_NEAR(p, expected, 4 * sd);
    EXPECT_NEAR(ratioSum / n, expected, 4 * sd);
}

TEST(CinematicTracking, FreePathsAreExponential) {
    // The mean distance to the first collision in an unbounded-enough homogeneous medium is
    // 1 / sigma (here sigma = -ln(0.7) = 0.357 per mm, the slab 200 mm deep).
    Fixture f(makeVolume({10, 10, 201}, [](auto, auto, auto) { return 255.0; }), ramp(0.3));
    const double sigma = -std::log(0.7);
    const IndexRay ray{{4.5, 4.5, 0}, {0, 0, 1}};
    double sum = 0;
    const int n = 20000;
    std::int64_t collisions = 0;
    for (int i = 0; i < n; ++i) {
        PathRandom rng(3, std::uint64_t(i), 0);
        double s = 0;
        float value = 0;
        ASSERT_TRUE(deltaTrack(f.medium, ray, 0, 200, rng, s, value, collisions));
        sum += s;
    }
    EXPECT_NEAR(sum / n, 1 / sigma, 4 * (1 / sigma) / std::sqrt(double(n)));
}

TEST(CinematicTracking, HeterogeneousMediumAgreesWithRayMarching) {
    // Bands of different density along z and an empty gap (bricks with a zero majorant), seen
    // along an oblique ray so the DDA crosses bricks on every axis.
    auto density = [](std::int64_t, std::int64_t j, std::int64_t k) {
        if (k >= 20 && k < 28)
            return 0.0;
        return double((k * 37 + j * 11) % 256);
    };
    Fixture f(makeVolume({24, 24, 64}, density), ramp(0.06));
    const Vec3d dir = normalize(Vec3d{0.15, 0.2, 1.0});
    const IndexRay ray{{3.2, 2.7, -0.5}, dir};
    const double length = 60.0;
    // The oracle: optical depth by the midpoint rule at 1/400 mm through the same field.
    double depth = 0;
    const int steps = 24000;
    for (int i = 0; i < steps; ++i) {
        float value = 0;
        depth += double(f.medium.sigma(ray.at((i + 0.5) * length / steps), value)) * length / steps;
    }
    const double expected = std::exp(-depth);
    ASSERT_GT(expected, 0.05);
    ASSERT_LT(expected, 0.9);
    const int n = 40000;
    int escaped = 0;
    double ratioSum = 0;
    std::int64_t collisions = 0;
    for (int i = 0; i < n; ++i) {
        PathRandom rng(11, std::uint64_t(i), 0);
        double s = 0;
        float value = 0;
        escaped += deltaTrack(f.medium, ray, 0, length, rng, s, value, collisions) ? 0 : 1;
        ratioSum += ratioTrack(f.medium, ray, 0, length, rng, collisions);
    }
    const double sd = std::sqrt(expected * (1 - expected) / n);
    EXPECT_NEAR(double(escaped) / n, expected, 4 * sd);
    EXPECT_NEAR(ratioSum / n, expected, 4 * sd);
}

TEST(CinematicTracking, MajorantAndMinorantBoundTheExtinctionInEveryBrick) {
    Fixture f(makeVolume({30, 20, 17},
                         [](auto i, auto j, auto k) { return double((i * j + k * 7) % 256); }),
              ramp(0.6));
    for (std::int64_t k = 0; k < 17; ++k)
        for (std::int64_t j = 0; j < 20; ++j)
            for (double x = -0.5; x < 29.5; x += 0.37) {
                const Vec3d p{x, double(j) + 0.3, double(k) + 0.6};
                float value = 0;
                const float s = f.medium.sigma(p, value);
                const auto bx = std::clamp<std::int64_t>(std::int64_t(std::floor(p.x / 8)), 0,
                                                         f.medium.brickDims().x - 1);
                const auto by = std::clamp<std::int64_t>(std::int64_t(std::floor(p.y / 8)), 0,
                                                         f.medium.brickDims().y - 1);
                const auto bz = std::clamp<std::int64_t>(std::int64_t(std::floor(p.z / 8)), 0,
                                                         f.medium.brickDims().z - 1);
                ASSERT_LE(s, f.medium.majorant({bx, by, bz}) * 1.0001f)
                    << x << " " << j << " " << k;
                ASSERT_GE(s, f.medium.minorant({bx, by, bz}) * 0.9999f)
                    << x << " " << j << " " << k;
            }
}

}  // namespace
}  // namespace lucent::cinematic
