// IsosurfaceOptions::maxBytes (issue 12, item 9): a noise volume is refused before its mesh
// exists, with the triangle count in the message; a smooth surface fits.
#include <gtest/gtest.h>
#include <lucent/surface/isosurface.h>
#include <lucent/surface/mesh_processing.h>

#include <cstdint>
#include <random>

namespace lucent::surface {

namespace {
Volume noise(int n) {
    VolumeGeometry g;
    g.dims = {n, n, n};
    Volume v = Volume::create(g, VoxelType::UInt8).value();
    std::mt19937 rng(3);
    for (auto& x : v.voxels<std::uint8_t>()) x = std::uint8_t(rng() & 0xff);
    return v;
}
}  // namespace

TEST(IsosurfaceBudget, NoiseIsRefusedNamingTheTriangles) {
    const Volume v = noise(48);
    IsosurfaceOptions o;
    o.iso = 128;
    const auto unbounded = extractIsosurface(v, o);
    ASSERT_TRUE(unbounded);
    const std::uint64_t bytes = meshBytes(*unbounded);
    ASSERT_GT(unbounded->triangleCount(), 100000u);

    o.maxBytes = bytes / 2;
    const auto refused = extractIsosurface(v, o);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().code, ErrorCode::TooLarge);
    EXPECT_NE(refused.error().message.find("triangles"), std::string::npos)
        << refused.error().message;

    o.maxBytes = 4 * bytes;  // room for the mesh and its merge
    EXPECT_TRUE(extractIsosurface(v, o));
}

TEST(IsosurfaceBudget, TheMaskAloneCanBeTooLarge) {
    const Volume v = noise(32);
    IsosurfaceOptions o;
    o.iso = 128;
    o.maxBytes = 1000;  // less than the 32^3-byte inside mask
    const auto refused = extractIsosurface(v, o);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().code, ErrorCode::TooLarge);
}

TEST(IsosurfaceBudget, ProcessingEstimateGrowsWithTheSteps) {
    const Volume v = noise(24);
    IsosurfaceOptions o;
    o.iso = 128;
    const auto mesh = extractIsosurface(v, o);
    ASSERT_TRUE(mesh);
    const auto base = processingBytes(*mesh, false, false, false);
    EXPECT_GT(base, 0u);
    EXPECT_GT(processingBytes(*mesh, false, true, false), base);
    EXPECT_GT(processingBytes(*mesh, false, false, true),
              processingBytes(*mesh, false, true, false));
}

}  // namespace lucent::surface
