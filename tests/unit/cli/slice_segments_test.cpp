// `lucent slice ... --segmentation SEG`: labels drawn over the slice, where they are in space.
#include <gtest/gtest.h>
#include <lucent/io/png_reader.h>
#include <lucent/volume/phantom.h>

#include "ball_case.h"
#include "cli_run.h"
#include "png_centroid.h"

namespace lucent {
namespace {

using cli_test::quote;
using cli_test::runLucent;

// A ball around the phantom's left marker, in a grid rotated and scaled against the phantom's,
// is drawn on the axial slice exactly where the marker shows.
TEST(SliceSegmentsCli, LabelInARotatedGridIsDrawnOnTheAnatomysMarker) {
    test::TempDir dir;
    ASSERT_EQ(runLucent("phantom " + quote(dir / "head.nii")).exitCode, 0);
    const Vec3d marker = headPhantomMarkers().leftMm;
    const auto grid = test::rotatedGrid(marker, 8, {0.7, 1.1, 0.9}, 50);
    ASSERT_TRUE(io::writeNifti(test::ballLabels(grid, marker, 4, 1), dir / "ball.nii"));
    const auto colors = dir / "colors.json";
    std::ofstream(colors) << R"({"1": {"name": "bead", "color": [0, 1, 0]}})";
    const std::string slice = "slice " + quote(dir / "head.nii") +
                              " --plane axial --interp nearest --position " +
                              std::to_string(marker.z);

    // Only the 2000 HU marker is white in a narrow window.
    ASSERT_EQ(runLucent(slice + " --window 20 --level 1990 -o " + quote(dir / "m.png")).exitCode,
              0);
    const auto r = runLucent(slice + " --window 20 --level 1990 --segmentation " +
                             quote(dir / "ball.nii") + " --segment-colors " + quote(colors) +
                             " --segment-opacity 1 -o " + quote(dir / "s.png"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto plain = io::readPng(dir / "m.png").value();
    const auto drawn = io::readPng(dir / "s.png").value();
    const auto white = cli_test::centroid(plain, [](const std::uint8_t* p) { return p[0] == 255; });
    const auto green =
        cli_test::centroid(drawn, [](const std::uint8_t* p) { return p[1] == 255 && p[0] == 0; });
    ASSERT_GT(white.count, 10);
    ASSERT_GT(green.count, 10);
    // Within about half a pixel (1.2 mm pixels).
    EXPECT_NEAR(green.x, white.x, 0.6);
    EXPECT_NEAR(green.y, white.y, 0.6);
}

TEST(SliceSegmentsCli, NeedsAPngAndAnIntegerLabelMap) {
    cli_test::BallCase c;
    const std::string base = "slice " + quote(c.anatomy) + " --segmentation ";
    const auto volumeOut = runLucent(base + quote(c.labels) + " -o " + quote(c.dir / "s.nii"));
    EXPECT_EQ(volumeOut.exitCode, 1) << volumeOut.err;
    const auto notLabels = runLucent(base + quote(c.anatomy) + " -o " + quote(c.dir / "s.png"));
    EXPECT_EQ(notLabels.exitCode, 2) << notLabels.err;
    EXPECT_EQ(cli_test::lineCount(notLabels.err), 1) << notLabels.err;
    EXPECT_FALSE(std::filesystem::exists(c.dir / "s.png"));
}

}  // namespace
}  // namespace lucent
