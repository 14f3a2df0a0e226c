// `lucent slice ... --overlay F`: a second volume fused on the slice, in world space.
#include <gtest/gtest.h>
#include <lucent/io/nifti.h>
#include <lucent/io/png_reader.h>
#include <lucent/volume/phantom.h>

#include <cmath>

#include "cli_run.h"
#include "png_centroid.h"

namespace lucent {
namespace {

using cli_test::quote;
using cli_test::runLucent;

// A blob of value 10 around `centre` on a 2 mm grid with x flipped (as SPM writes).
Volume blob(const Vec3d& centre) {
    VolumeGeometry g;
    g.dims = {24, 24, 24};
    g.spacingMm = {2, 2, 2};
    g.direction = Mat3::diagonal({-1, 1, 1});
    g.originMm = centre + Vec3d{23, -23, -23};
    Volume v = Volume::create(g, VoxelType::Float32).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < 24; ++k)
        for (std::int64_t j = 0; j < 24; ++j)
            for (std::int64_t i = 0; i < 24; ++i) {
                const double r = length(w.apply({double(i), double(j), double(k)}) - centre);
                v.setValue(i, j, k, 10 * std::exp(-r * r / (2 * 4.0 * 4.0)));
            }
    return v;
}

TEST(SliceOverlayCli, HotSpotOnAFlippedGridIsDrawnOnTheAnatomysMarker) {
    test::TempDir dir;
    ASSERT_EQ(runLucent("phantom " + quote(dir / "head.nii")).exitCode, 0);
    const Vec3d marker = headPhantomMarkers().leftMm;
    ASSERT_TRUE(io::writeNifti(blob(marker), dir / "pet.nii"));
    const std::string slice = "slice " + quote(dir / "head.nii") +
                              " --plane axial --window 20 --level 1990 --position " +
                              std::to_string(marker.z);
    ASSERT_EQ(runLucent(slice + " -o " + quote(dir / "m.png")).exitCode, 0);
    // gray at full opacity: the overlay's bright core replaces the (black) background.
    const auto r =
        runLucent(slice + " --overlay " + quote(dir / "pet.nii") +
                  " --overlay-colormap gray --overlay-range 5,10 --overlay-opacity 1 -o " +
                  quote(dir / "f.png"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto plain = io::readPng(dir / "m.png").value();
    const auto fused = io::readPng(dir / "f.png").value();
    const auto white = cli_test::centroid(plain, [](const std::uint8_t* p) { return p[0] == 255; });
    // The overlay's brightest pixels (the upper half of the range).
    const auto hot = cli_test::centroid(fused, [](const std::uint8_t* p) { return p[0] >= 128; });
    ASSERT_GT(white.count, 10);
    ASSERT_GT(hot.count, 4);
    EXPECT_NEAR(hot.x, white.x, 0.7);
    EXPECT_NEAR(hot.y, white.y, 0.7);
}

TEST(SliceOverlayCli, BadOverlayOptionsAreOneLineUsageErrors) {
    test::TempDir dir;
    ASSERT_EQ(runLucent("phantom " + quote(dir / "head.nii") + " --dims 32,32,32").exitCode, 0);
    const std::string base = "slice " + quote(dir / "head.nii") + " -o " + quote(dir / "s.png") +
                             " --overlay " + quote(dir / "head.nii");
    for (const char* extra :
         {" --overlay-colormap rainbow", " --overlay-range 5", " --overlay-range 8,3",
          " --overlay-range 1,2 --overlay-window 4,5", " --overlay-opacity 2",
          " --overlay-opacity nan", " --segment-opacity nan", " --show-segments 0"}) {
        const auto r = runLucent(base + extra);
        EXPECT_EQ(r.exitCode, 1) << extra << ": " << r.err;
        EXPECT_EQ(cli_test::lineCount(r.err), 1) << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "s.png"));
}

}  // namespace
}  // namespace lucent
