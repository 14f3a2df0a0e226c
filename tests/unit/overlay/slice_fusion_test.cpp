#include <gtest/gtest.h>
#include <lucent/io/open.h>
#include <lucent/mpr/plane.h>
#include <lucent/overlay/slice_fusion.h>
#include <lucent/volume/phantom.h>
#include <support/test_support.h>

#include <cmath>

namespace lucent::overlay {
namespace {

// A Gaussian blob around `centre` on a 2 mm grid with x flipped (as SPM writes), unrelated
// to the phantom's 1.2 mm grid.
Volume blob(const Vec3d& centre) {
    VolumeGeometry g;
    g.dims = {40, 40, 40};
    g.spacingMm = {2, 2, 2};
    g.direction = Mat3::diagonal({-1, 1, 1});
    g.originMm = centre + Vec3d{39, -39, -39};
    Volume v = Volume::create(g, VoxelType::Float32).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < 40; ++k)
        for (std::int64_t j = 0; j < 40; ++j)
            for (std::int64_t i = 0; i < 40; ++i) {
                const double r = length(w.apply({double(i), double(j), double(k)}) - centre);
                v.setValue(i, j, k, 10 * std::exp(-r * r / (2 * 6.0 * 6.0)));
            }
    return v;
}

TEST(SliceFusion, HotSpotInAnotherGridLandsOnTheAnatomysMarker) {
    const Volume phantom = makeHeadPhantom().value();
    const Vec3d marker = headPhantomMarkers().leftMm;
    const auto plane =
        mpr::planeAtPosition(mpr::Orientation::Axial, phantom.geometry(), marker.z).value();
    const auto image = mpr::reslice(phantom, plane).value();
    const auto values =
        resampleOnSlice(blob(marker), image.geometry, image.width, image.height).value();
    ASSERT_EQ(values.size(), image.values.size());

    std::size_t best = 0;
    for (std::size_t n = 0; n < values.size(); ++n) {
        if (!std::isnan(values[n]) && (std::isnan(values[best]) || values[n] > values[best])) {
            best = n;
        }
    }
    const auto& g = image.geometry;
    const int x = int(best % std::size_t(image.width)), y = int(best / std::size_t(image.width));
    const Vec3d at = g.originMm + g.u * (x * g.pixelSpacingMm) + g.v * (y * g.pixelSpacingMm);
    EXPECT_LT(length(at - marker), g.pixelSpacingMm);  // the peak pixel is the marker's
    // The blob's centre lies between voxel centres (1 mm off on each axis): linear
    // interpolation there gives about 10 * exp(-3 / 72) = 9.59.
    EXPECT_NEAR(values[best], 9.59, 0.1);
    // Pixels beyond the blob's grid are outside: NaN, not a clamped edge value.
    EXPECT_TRUE(std::isnan(values[0]));
}

TEST(SliceFusion, BlendsOnlyWhereTheValueIsInRange) {
    std::vector<std::uint8_t> rgb(3 * 3, 100);
    const std::vector<float> values = {std::nanf(""), 1, 8};
    blendOverSlice(rgb, values, {Colormap::Gray, 2, 8, 0.5f});
    EXPECT_EQ(rgb[0], 100);  // NaN: outside
    EXPECT_EQ(rgb[3], 100);  // below the range
    EXPECT_EQ(rgb[6], 178);  // white at half opacity over 100
}

// SOURCES.md: spmMotor's largest t (12.16) is at MNI (48, -14, 56), i.e. LPS (-48, 14, 56).
TEST(SliceFusion, SharedSpmMapPeaksWhereItsSourceSays) {
    LUCENT_REQUIRE_DATA(path, "mri_labels_fusion_mni/spmMotor.nii.gz");
    const Volume spm = io::open(path).value();
    const auto plane = mpr::Plane::standard(mpr::Orientation::Axial, {-48, 14, 56});
    mpr::SliceGeometry g;
    g.u = plane.u;
    g.v = plane.v;
    g.normal = plane.normal;
    g.pixelSpacingMm = 2;
    g.originMm = Vec3d{-48, 14, 56} - g.u * 10.0 - g.v * 10.0;  // 11 x 11 pixels around it
    const auto values = resampleOnSlice(spm, g, 11, 11).value();
    EXPECT_NEAR(values[5 * 11 + 5], 12.16, 0.05);
    for (const float v : values) EXPECT_LE(v, 12.17f);
}

}  // namespace
}  // namespace lucent::overlay
