// `lucent render ... --segmentation SEG`: the label drawn in 3D where it is in space, the
// scene file carrying it, the checks of its flags, and `bench render`'s ratio.
#include <gtest/gtest.h>
#include <lucent/io/open.h>
#include <lucent/io/png_reader.h>
#include <lucent/render/render_options.h>
#include <lucent/volume/phantom.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "ball_case.h"
#include "cli_run.h"
#include "png_centroid.h"

namespace lucent {
namespace {

using cli_test::quote;
using cli_test::runLucent;

constexpr int kSize = 160;

struct PhantomBall {
    test::TempDir dir;
    std::filesystem::path head = dir / "head.nii", ball = dir / "ball.nii",
                          colors = dir / "colors.json";
    Vec3d marker = headPhantomMarkers().leftMm;
    PhantomBall() {
        EXPECT_EQ(runLucent("phantom " + quote(head)).exitCode, 0);
        const auto grid = test::rotatedGrid(marker, 10, {0.7, 1.1, 0.9}, 50);
        EXPECT_TRUE(io::writeNifti(test::ballLabels(grid, marker, 6, 1), ball));
        std::ofstream(colors) << R"({"1": {"name": "bead", "color": [0, 1, 0]}})";
    }
    std::string render(const std::string& extra, const std::filesystem::path& out) const {
        return "render " + quote(head) + " --parallel --size " + std::to_string(kSize) + "x" +
               std::to_string(kSize) + " " + extra + " -o " + quote(out);
    }
};

bool greenish(const std::uint8_t* p) {
    return p[3] > 127 && p[1] > 2 * p[0] && p[1] > 2 * p[2];
}

// The ball, segments only on a transparent background, is centred where the library's camera
// projects the marker, with its radius.
TEST(RenderSegmentsCli, BallInARotatedGridIsDrawnWhereItsCentreProjects) {
    PhantomBall c;
    const auto r = runLucent(c.render("--segmentation " + quote(c.ball) + " --segment-colors " +
                                          quote(c.colors) + " --anatomy-opacity 0 --transparent",
                                      c.dir / "s.png"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto img = io::readPng(c.dir / "s.png").value();
    const auto green = cli_test::centroid(img, greenish);
    ASSERT_GT(green.count, 20);

    auto volume = std::make_shared<const Volume>(io::open(c.head).value());
    render::RenderOptions o;
    o.parallel = true;
    o.width = o.height = kSize;
    const render::Camera camera = render::cameraFor(*volume, o);
    const render::RayGenerator rays(camera, 1.0);
    double u = 0, v = 0;
    ASSERT_TRUE(rays.project(c.marker, u, v));
    EXPECT_NEAR(green.x, (u + 1) * 0.5 * kSize - 0.5, 1.0);
    EXPECT_NEAR(green.y, (1 - v) * 0.5 * kSize - 0.5, 1.0);
    const double pixelMm = 2 * camera.parallelScale / kSize;
    EXPECT_NEAR(std::sqrt(green.count / M_PI), 6 / pixelMm, 1.0);
}

TEST(RenderSegmentsCli, SceneFileCarriesTheSegmentationAndHiddenLabelsVanish) {
    PhantomBall c;
    const std::string seg = "--segmentation " + quote(c.ball) + " --segment-colors " +
                            quote(c.colors) + " --anatomy-opacity 0.3";
    const auto a =
        runLucent(c.render(seg + " --save-scene " + quote(c.dir / "s.json"), c.dir / "a.png"));
    ASSERT_EQ(a.exitCode, 0) << a.err;
    const auto b =
        runLucent("render --scene " + quote(c.dir / "s.json") + " -o " + quote(c.dir / "b.png"));
    ASSERT_EQ(b.exitCode, 0) << b.err;
    EXPECT_EQ(io::readPng(c.dir / "a.png").value().rgba, io::readPng(c.dir / "b.png").value().rgba);
    const auto scene = nlohmann::json::parse(cli_test::slurp(c.dir / "s.json"));
    EXPECT_NEAR(scene["segmentations"][0]["anatomyOpacity"].get<double>(), 0.3, 1e-6);

    // --show-segments without label 1 (naming an absent label, noted): no green.
    const auto hidden = runLucent(c.render(seg + " --show-segments 2", c.dir / "h.png"));
    ASSERT_EQ(hidden.exitCode, 0) << hidden.err;
    EXPECT_NE(hidden.err.find("does not hold"), std::string::npos) << hidden.err;
    EXPECT_EQ(cli_test::centroid(io::readPng(c.dir / "h.png").value(), greenish).count, 0);
    EXPECT_GT(cli_test::centroid(io::readPng(c.dir / "a.png").value(), greenish).count, 20);
}

TEST(RenderSegmentsCli, NoOverlapWarnsAndRendersTheAnatomy) {
    PhantomBall c;
    const Vec3d far{500, 500, 500};
    const auto grid = test::rotatedGrid(far, 10, {1, 1, 1}, 10);
    ASSERT_TRUE(io::writeNifti(test::ballLabels(grid, far, 6, 1), c.dir / "far.nii"));
    ASSERT_EQ(runLucent(c.render("", c.dir / "plain.png")).exitCode, 0);
    const auto r =
        runLucent(c.render("--segmentation " + quote(c.dir / "far.nii"), c.dir / "far.png"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("does not overlap"), std::string::npos) << r.err;
    EXPECT_EQ(io::readPng(c.dir / "plain.png").value().rgba,
              io::readPng(c.dir / "far.png").value().rgba);
}

TEST(RenderSegmentsCli, RefusesNonIntegerLabelsAndBadValues) {
    cli_test::BallCase c;
    const std::string base = "render " + quote(c.anatomy) + " --size 32x32 ";
    const auto out = " -o " + quote(c.dir / "r.png");
    const auto notLabels = runLucent(base + "--segmentation " + quote(c.anatomy) + out);
    EXPECT_EQ(notLabels.exitCode, 2) << notLabels.err;
    EXPECT_EQ(cli_test::lineCount(notLabels.err), 1) << notLabels.err;
    const std::string seg = "--segmentation " + quote(c.labels) + " ";
    for (const std::string bad :
         {seg + "--anatomy-opacity nan", seg + "--anatomy-opacity -1", seg + "--anatomy-opacity 2",
          seg + "--segment-opacity 1.5", seg + "--segment-opacity nan", seg + "--show-segments 0",
          seg + "--show-segments 1,x", seg + "--mode mip", std::string("--anatomy-opacity 0.5"),
          std::string("--show-segments 3"),
          seg + "--segment-colors " + quote(c.dir / "none.json")}) {
        const auto r = runLucent(base + bad + out);
        EXPECT_NE(r.exitCode, 0) << bad;
        EXPECT_EQ(cli_test::lineCount(r.err), 1) << bad << ": " << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(c.dir / "r.png"));
    const auto missing = runLucent(base + "--segmentation " + quote(c.dir / "none.nii") + out);
    EXPECT_EQ(missing.exitCode, 2) << missing.err;
    const auto sameAsOutput =
        runLucent(base + "--segmentation " + quote(c.labels) + " -o " + quote(c.labels));
    EXPECT_EQ(sameAsOutput.exitCode, 1) << sameAsOutput.err;
}

TEST(RenderSegmentsCli, HelpListsTheSegmentFlags) {
    const auto r = runLucent("render --help");
    ASSERT_EQ(r.exitCode, 0);
    for (const char* flag : {"--segmentation", "--segment-colors", "--segment-opacity",
                             "--show-segments", "--anatomy-opacity"})
        EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
}

TEST(RenderSegmentsCli, BenchReportsThePlainAndSegmentedMediansAndTheirRatio) {
    cli_test::BallCase c;
    const auto r = runLucent("bench render " + quote(c.anatomy) + " --size 48x48 --frames 2 " +
                             "--segmentation " + quote(c.labels) + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.contains("segmented_median_ms"));
    EXPECT_GT(j["segmented_ratio"].get<double>(), 0);
}

}  // namespace
}  // namespace lucent
