#include <gtest/gtest.h>
#include <lucent/io/open.h>
#include <lucent/surface/isosurface.h>
#include <lucent/surface/mesh.h>

#include <cmath>
#include <numbers>
#include <random>

#include "support/test_support.h"
#include "surface_test_util.h"

namespace lucent::surface {
namespace {

constexpr double kPi = std::numbers::pi;

struct SphereCase {
    const char* name;
    Vec3d spacingMm;
    Mat3 direction;
    Vec3i dims;
};

class SphereTest : public ::testing::TestWithParam<int> {};

SphereCase sphereCase(int n) {
    switch (n) {
        case 0:
            return {"isotropic", {1, 1, 1}, Mat3::identity(), {56, 56, 56}};
        case 1:
            return {"anisotropic", {0.8, 1.1, 1.4}, Mat3::identity(), {64, 48, 40}};
        default:
            return {"anisotropic-rotated", {0.8, 1.1, 1.4}, test::tiltedRotation(), {64, 48, 40}};
    }
}

TEST_P(SphereTest, ClosedAccurateAndOutward) {
    const SphereCase c = sphereCase(GetParam());
    SCOPED_TRACE(c.name);
    VolumeGeometry g;
    g.dims = c.dims;
    g.spacingMm = c.spacingMm;
    g.direction = c.direction;
    g.originMm = {-12.5, 40.25, 300};
    const double r = 20;
    Vec3d centre;
    const Volume v = test::sphereVolume(g, r, &centre);
    IsosurfaceOptions o;
    o.iso = 0;
    auto mesh = extractIsosurface(v, o);
    ASSERT_TRUE(mesh) << mesh.error().describe();
    ASSERT_GT(mesh->triangleCount(), 1000u);
    ASSERT_EQ(mesh->normals.size(), mesh->positions.size());

    const MeshMetrics m = measureMesh(*mesh);
    EXPECT_TRUE(m.closed) << m.boundaryEdges << " boundary, " << m.nonManifoldEdges
                          << " non-manifold";
    EXPECT_TRUE(m.consistentlyOriented);
    const double area = 4 * kPi * r * r, volume = 4.0 / 3.0 * kPi * r * r * r;
    EXPECT_NEAR(m.areaMm2, area, 0.01 * area);
    EXPECT_NEAR(m.volumeMm3, volume, 0.01 * volume);

    for (std::size_t i = 0; i < mesh->positions.size(); ++i) {
        const Vec3f& pf = mesh->positions[i];
        const Vec3d p{pf.x, pf.y, pf.z};
        const Vec3d n{mesh->normals[i].x, mesh->normals[i].y, mesh->normals[i].z};
        ASSERT_NEAR(length(p - centre), r, 0.05) << "vertex " << i;
        ASSERT_GT(dot(n, normalize(p - centre)), 0.99) << "vertex " << i;
    }
    // The winding agrees with the normals: triangle normals point outward too.
    for (std::size_t t = 0; t < mesh->triangleCount(); ++t) {
        const Vec3f a = mesh->positions[mesh->indices[3 * t]];
        const Vec3f b = mesh->positions[mesh->indices[3 * t + 1]];
        const Vec3f cc = mesh->positions[mesh->indices[3 * t + 2]];
        const Vec3f fn = cross(b - a, cc - a);
        const Vec3f mid = (a + b + cc) / 3.0f;
        const Vec3d out{mid.x - centre.x, mid.y - centre.y, mid.z - centre.z};
        if (length(fn) < 1e-6f)
            continue;
        ASSERT_GT(dot(Vec3d{fn.x, fn.y, fn.z}, out), 0) << "triangle " << t;
    }
}

INSTANTIATE_TEST_SUITE_P(Geometries, SphereTest, ::testing::Values(0, 1, 2));

TEST(Isosurface, SameMeshForAnyThreadCount) {
    VolumeGeometry g;
    g.dims = {50, 45, 40};
    g.spacingMm = {0.9, 1.0, 1.2};
    const Volume v = test::fieldVolume(g, [](const Vec3d& p) {
        return std::sin(p.x * 0.3) + std::cos(p.y * 0.25) + std::sin(p.z * 0.2 + p.x * 0.05);
    });
    IsosurfaceOptions o;
    o.iso = 0.3;
    o.threads = 1;
    auto one = extractIsosurface(v, o);
    o.threads = 2;
    auto two = extractIsosurface(v, o);
    o.threads = 7;
    auto seven = extractIsosurface(v, o);
    ASSERT_TRUE(one && two && seven);
    ASSERT_GT(one->triangleCount(), 100u);
    EXPECT_TRUE(one->positions == two->positions);
    EXPECT_TRUE(one->normals == two->normals);
    EXPECT_TRUE(one->indices == two->indices);
    EXPECT_TRUE(one->indices == seven->indices);
    EXPECT_TRUE(one->positions == seven->positions);
}

// Random values make every ambiguous face and cell configuration appear; with the border
// below iso the surface never leaves the grid, so a consistent table must give a closed,
// consistently oriented manifold.
TEST(Isosurface, RandomVolumesGiveClosedManifolds) {
    for (unsigned seed = 1; seed <= 40; ++seed) {
        std::mt19937 rng(seed);
        VolumeGeometry g;
        g.dims = {12, 12, 12};
        Volume v = Volume::create(g, seed % 2 ? VoxelType::Float32 : VoxelType::UInt8).value();
        std::uniform_real_distribution<double> uniform(0, 1);
        std::uniform_int_distribution<int> small(0, 3);
        for (std::int64_t k = 0; k < 12; ++k) {
            for (std::int64_t j = 0; j < 12; ++j) {
                for (std::int64_t i = 0; i < 12; ++i) {
                    const bool border = i == 0 || j == 0 || k == 0 || i == 11 || j == 11 || k == 11;
                    // uint8 volumes take values 0..3 with iso 2: many voxels exactly at iso.
                    const double value = seed % 2 ? uniform(rng) : double(small(rng));
                    v.setValue(i, j, k, border ? 0.0 : value);
                }
            }
        }
        IsosurfaceOptions o;
        o.iso = seed % 2 ? 0.5 : 2.0;
        auto mesh = extractIsosurface(v, o);
        ASSERT_TRUE(mesh) << mesh.error().describe();
        const MeshMetrics m = measureMesh(*mesh);
        EXPECT_TRUE(m.closed) << "seed " << seed << ": " << m.boundaryEdges << " boundary, "
                              << m.nonManifoldEdges << " non-manifold edges";
        EXPECT_TRUE(m.consistentlyOriented) << "seed " << seed;
        EXPECT_GT(m.volumeMm3, 0) << "seed " << seed;
    }
}

// A single voxel above iso: one closed octahedron-like cell group with a known count.
TEST(Isosurface, SingleVoxelIsAClosedOctahedron) {
    VolumeGeometry g;
    g.dims = {3, 3, 3};
    Volume v = Volume::create(g, VoxelType::Float32).value();
    v.setValue(1, 1, 1, 1.0);
    IsosurfaceOptions o;
    o.iso = 0.5;
    auto mesh = extractIsosurface(v, o);
    ASSERT_TRUE(mesh);
    // Six crossed edges (one per axis direction), eight cells with one triangle each.
    EXPECT_EQ(mesh->vertexCount(), 6u);
    EXPECT_EQ(mesh->triangleCount(), 8u);
    const MeshMetrics m = measureMesh(*mesh);
    EXPECT_TRUE(m.consistentlyOriented);
    // Octahedron with vertices at distance 0.5: volume 4/3 * 0.5^3.
    EXPECT_NEAR(m.volumeMm3, 4.0 / 3.0 * 0.125, 1e-6);
}

TEST(Isosurface, IsoOutsideTheDataRangeIsAnError) {
    VolumeGeometry g;
    g.dims = {8, 8, 8};
    Volume v = Volume::create(g, VoxelType::Int16).value();
    v.setValue(3, 3, 3, 100);
    for (double iso : {-5.0, 0.0, 100.5, 40000.0, -40000.0}) {
        IsosurfaceOptions o;
        o.iso = iso;
        auto mesh = extractIsosurface(v, o);
        ASSERT_FALSE(mesh) << iso;
        EXPECT_EQ(mesh.error().code, ErrorCode::InvalidArgument);
        EXPECT_NE(mesh.error().message.find("outside the data range"), std::string::npos)
            << mesh.error().message;
    }
    IsosurfaceOptions o;
    o.iso = 100;  // equal to the maximum: voxels >= iso are inside
    EXPECT_TRUE(extractIsosurface(v, o));
}

TEST(Isosurface, FlatVolumeIsRejected) {
    VolumeGeometry g;
    g.dims = {8, 8, 1};
    Volume v = Volume::create(g, VoxelType::UInt8).value();
    IsosurfaceOptions o;
    o.iso = 1;
    auto mesh = extractIsosurface(v, o);
    ASSERT_FALSE(mesh);
    EXPECT_EQ(mesh.error().code, ErrorCode::InvalidArgument);
}

TEST(Isosurface, CancelledThroughProgress) {
    VolumeGeometry g;
    g.dims = {20, 20, 20};
    const Volume v = test::sphereVolume(g, 6);
    IsosurfaceOptions o;
    o.iso = 0;
    int calls = 0;
    o.progress = [&](double) { return ++calls < 2; };
    auto mesh = extractIsosurface(v, o);
    ASSERT_FALSE(mesh);
    EXPECT_EQ(mesh.error().code, ErrorCode::Cancelled);
    EXPECT_NE(mesh.error().message.find("cancelled"), std::string::npos);
}

TEST(Isosurface, RasNegatesXAndYKeepingOrientation) {
    VolumeGeometry g;
    g.dims = {30, 30, 30};
    g.originMm = {10, 20, 30};
    const Volume v = test::sphereVolume(g, 8);
    IsosurfaceOptions o;
    auto lps = extractIsosurface(v, o).value();
    Mesh ras = lps;
    toRas(ras);
    EXPECT_EQ(ras.positions[5].x, -lps.positions[5].x);
    EXPECT_EQ(ras.positions[5].y, -lps.positions[5].y);
    EXPECT_EQ(ras.positions[5].z, lps.positions[5].z);
    EXPECT_EQ(ras.normals[5].x, -lps.normals[5].x);
    EXPECT_NEAR(signedVolume(ras), signedVolume(lps), 1e-6 * signedVolume(lps));
}

TEST(Isosurface, RealCtHeadPhantom) {
    LUCENT_REQUIRE_DATA(dir, "ct_head_phantom_philips_1mm_dicom");
    auto volume = io::open(dir);
    if (!volume && volume.error().code == ErrorCode::Unsupported) {
        GTEST_SKIP() << "DICOM reader not available: " << volume.error().describe();
    }
    ASSERT_TRUE(volume) << volume.error().describe();
    IsosurfaceOptions o;
    o.iso = 500;
    auto mesh = extractIsosurface(*volume, o);
    ASSERT_TRUE(mesh) << mesh.error().describe();
    EXPECT_GT(mesh->triangleCount(), 10000u);
    const Box3 bounds = volume->geometry().worldBounds();
    for (const Vec3f& p : mesh->positions) {
        ASSERT_GE(p.x, bounds.lower.x - 1e-3);
        ASSERT_LE(p.x, bounds.upper.x + 1e-3);
        ASSERT_GE(p.z, bounds.lower.z - 1e-3);
        ASSERT_LE(p.z, bounds.upper.z + 1e-3);
    }
    // SOURCES.md: the phantom's rows run 694.21 .. 833.21 mm in z.
    EXPECT_GT(bounds.lower.z, 690);
    EXPECT_LT(bounds.upper.z, 840);
}

}  // namespace
}  // namespace lucent::surface
