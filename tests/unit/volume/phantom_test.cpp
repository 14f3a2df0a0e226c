#include <gtest/gtest.h>
#include <lucent/volume/phantom.h>

namespace lucent {

namespace {
HeadPhantomOptions smallPhantom() {
    HeadPhantomOptions o;
    o.dims = {64, 72, 64};
    o.spacingMm = {3, 3, 3};
    return o;
}
}  // namespace

TEST(HeadPhantom, IsDeterministic) {
    auto a = makeHeadPhantom(smallPhantom());
    auto b = makeHeadPhantom(smallPhantom());
    ASSERT_TRUE(a && b);
    EXPECT_TRUE(std::equal(a->bytes().begin(), a->bytes().end(), b->bytes().begin()));
}

TEST(HeadPhantom, HasCtValuesAndCentredGeometry) {
    auto v = makeHeadPhantom(smallPhantom());
    ASSERT_TRUE(v);
    EXPECT_EQ(v->type(), VoxelType::Int16);
    EXPECT_EQ(v->info().modality, "CT");
    const ValueRange r = v->range();
    EXPECT_EQ(r.min, -1000);  // air
    EXPECT_EQ(r.max, kPhantomLeftMarkerHu);
    // Corner is air, the centre is brain (soft-tissue HU).
    EXPECT_EQ(v->value(0, 0, 0), -1000);
    const double centre = v->value(32, 36, 32);
    EXPECT_GT(centre, 0);
    EXPECT_LT(centre, 100);
    const Box3 b = v->geometry().worldBounds();
    EXPECT_NEAR(b.center().x, 0, 1e-9);
    EXPECT_NEAR(b.center().y, 0, 1e-9);
    EXPECT_NEAR(b.center().z, 0, 1e-9);
}

TEST(HeadPhantom, MarkersSitOnTheirAnatomicalSides) {
    const auto options = smallPhantom();
    auto v = makeHeadPhantom(options);
    ASSERT_TRUE(v);
    const PhantomMarkers expected = headPhantomMarkers(options);
    auto left = centroidOfValue(*v, kPhantomLeftMarkerHu);
    auto anterior = centroidOfValue(*v, kPhantomAnteriorMarkerHu);
    auto superior = centroidOfValue(*v, kPhantomSuperiorMarkerHu);
    ASSERT_TRUE(left && anterior && superior);
    // LPS: left is +x, anterior is -y, superior is +z.
    EXPECT_GT(left->x, 50);
    EXPECT_LT(anterior->y, -50);
    EXPECT_GT(superior->z, 50);
    const double tol = 1.6;  // half a 3 mm voxel plus rounding of the cube to the grid
    EXPECT_NEAR(left->x, expected.leftMm.x, tol);
    EXPECT_NEAR(anterior->y, expected.anteriorMm.y, tol);
    EXPECT_NEAR(superior->z, expected.superiorMm.z, tol);
}

}  // namespace lucent
