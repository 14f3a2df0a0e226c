// `lucent surface INPUT --segmentation SEG -o FOLDER`: one mesh per label, named after it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "ball_case.h"
#include "cli_run.h"

namespace lucent {
namespace {

using cli_test::quote;
using cli_test::runLucent;

TEST(SurfaceSegmentsCli, WritesOneNamedClosedMeshPerLabelOfTheRightVolume) {
    cli_test::BallCase c;
    const auto colors = c.dir / "colors.json";
    std::ofstream(colors) << R"({"3": {"name": "left lesion/1"}})";
    const auto folder = c.dir / "meshes";
    const std::string args = "surface " + quote(c.anatomy) + " --segmentation " + quote(c.labels) +
                             " --segment-colors " + quote(colors) + " -o " + quote(folder);
    const auto r = runLucent(args);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // The name, made safe for a file name.
    const auto mesh = folder / "3_left_lesion_1.stl";
    ASSERT_TRUE(std::filesystem::is_regular_file(mesh)) << r.out;
    // The printed enclosed volume is the ball's (smoothed meshes lose ~2 %).
    const auto at = r.out.find("mL");
    ASSERT_NE(at, std::string::npos) << r.out;
    const double ml = std::stod(r.out.substr(r.out.rfind("triangles", at) + 9));
    const double ballMl = 4.0 / 3.0 * M_PI * std::pow(cli_test::kRadiusMm, 3) / 1000.0;
    EXPECT_NEAR(ml, ballMl, 0.03 * ballMl) << r.out;

    // Run again: the folder of meshes is replaced as a whole.
    const auto again = runLucent(args + " --mesh-format ply");
    ASSERT_EQ(again.exitCode, 0) << again.err;
    EXPECT_FALSE(std::filesystem::exists(mesh));
    EXPECT_TRUE(std::filesystem::is_regular_file(folder / "3_left_lesion_1.ply"));
}

TEST(SurfaceSegmentsCli, OptionMistakesAreOneLineUsageErrors) {
    cli_test::BallCase c;
    const std::string base = "surface " + quote(c.anatomy) + " -o " + quote(c.dir / "m");
    for (const std::string& extra :
         {std::string(""), " --segmentation " + quote(c.labels) + " --iso 1",
          " --segmentation " + quote(c.labels) + " --show-segments 3,zero",
          " --segmentation " + quote(c.labels) + " --mesh-format vtk",
          " --segmentation " + quote(c.labels) + " --smooth -1",
          " --segmentation " + quote(c.labels) + " --decimate nan"}) {
        const auto r = runLucent(base + extra);
        EXPECT_EQ(r.exitCode, 1) << extra << ": " << r.err;
        EXPECT_EQ(cli_test::lineCount(r.err), 1) << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(c.dir / "m"));
}

TEST(SurfaceSegmentsCli, AFolderHoldingOtherFilesIsNeverReplaced) {
    cli_test::BallCase c;
    const auto folder = c.dir / "mine";
    std::filesystem::create_directory(folder);
    std::ofstream(folder / "notes.txt") << "keep me";
    const auto r = runLucent("surface " + quote(c.anatomy) + " --segmentation " + quote(c.labels) +
                             " -o " + quote(folder));
    EXPECT_NE(r.exitCode, 0);
    EXPECT_TRUE(std::filesystem::is_regular_file(folder / "notes.txt"));
}

}  // namespace
}  // namespace lucent
