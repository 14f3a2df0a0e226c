// `lucent render ... --overlay F`: a second volume fused in 3D, in world space; its flags are
// the slice command's, scene files carry it.
#include <gtest/gtest.h>
#include <lucent/io/nifti.h>
#include <lucent/io/png_reader.h>
#include <lucent/render/camera.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/phantom.h>
#include <support/label_fixtures.h>

#include <cmath>

#include "cli_run.h"
#include "png_centroid.h"

namespace lucent {
namespace {

using cli_test::quote;
using cli_test::runLucent;

// A Gaussian blob (peak 10, sigma 5 mm) around `centre` in a rotated, anisotropic grid.
Volume blob(const Vec3d& centre) {
    const VolumeGeometry g = test::rotatedGrid(centre, 24, {1.5, 2.0, 1.1}, 30);
    Volume v = Volume::create(g, VoxelType::Float32).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k)
        for (std::int64_t j = 0; j < g.dims.y; ++j)
            for (std::int64_t i = 0; i < g.dims.x; ++i) {
                const double r = length(w.apply({double(i), double(j), double(k)}) - centre);
                v.setValue(i, j, k, 10 * std::exp(-r * r / (2 * 5.0 * 5.0)));
            }
    return v;
}

struct HeadCase {
    test::TempDir dir;
    Vec3d centre;
    std::string head = (dir / "head.nii").string(), pet = (dir / "pet.nii").string();
    // Seen from the left with everything left of the blob's centre clipped away: the blob's
    // cross-section faces the camera.
    std::string render;
    HeadCase() {
        HeadPhantomOptions o;
        o.dims = {64, 76, 64};
        o.spacingMm = {3, 3, 3};
        const Volume anatomy = makeHeadPhantom(o).value();
        EXPECT_TRUE(io::writeNifti(anatomy, head));
        centre = anatomy.geometry().worldBounds().center() + Vec3d{10, 15, -12};
        EXPECT_TRUE(io::writeNifti(blob(centre), pet));
        char clip[128];
        std::snprintf(clip, sizeof clip, "%g,%g,%g,-1,0,0", centre.x, centre.y, centre.z);
        render = "render " + quote(head) + " --view left --size 128x128 --clip " + clip;
    }
};

TEST(RenderOverlayCli, HotSpotInAnotherGridAppearsAtItsProjectedCentre) {
    HeadCase c;
    const auto scenePath = c.dir / "fused.json";
    const auto r = runLucent(c.render + " --overlay " + quote(c.pet) +
                             " --overlay-colormap hot --overlay-range 4,10 --overlay-opacity 0.9"
                             " --save-scene " +
                             quote(scenePath) + " -o " + quote(c.dir / "f.png"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    ASSERT_EQ(runLucent(c.render + " -o " + quote(c.dir / "p.png")).exitCode, 0);
    const auto fused = io::readPng(c.dir / "f.png").value();
    const auto plain = io::readPng(c.dir / "p.png").value();
    // The overlay's pixels: much redder than the plain image's (whose skin is reddish too).
    ASSERT_EQ(fused.rgba.size(), plain.rgba.size());
    const std::uint8_t* base = plain.rgba.data();
    const std::uint8_t* first = fused.rgba.data();
    auto hot = [&](const std::uint8_t* p) {
        const std::uint8_t* q = base + (p - first);
        return (int(p[0]) - int(p[2])) - (int(q[0]) - int(q[2])) > 40;
    };
    const auto spot = cli_test::centroid(fused, hot);
    ASSERT_GT(spot.count, 10);
    // The scene records the camera: project the blob's centre with it.
    const auto scene = scene::loadSceneFile(scenePath);
    ASSERT_TRUE(scene) << scene.error().describe();
    ASSERT_TRUE(scene->overlay);
    EXPECT_EQ(scene->overlay->colormap, "hot");
    ASSERT_TRUE(scene->overlay->range);
    EXPECT_EQ(scene->overlay->range->first, 4);
    ASSERT_TRUE(scene->render.camera);
    double u = 0, v = 0;
    ASSERT_TRUE(render::RayGenerator(*scene->render.camera, 1.0).project(c.centre, u, v));
    EXPECT_NEAR(spot.x, (u + 1) * 64 - 0.5, 1.5);
    EXPECT_NEAR(spot.y, (1 - v) * 64 - 0.5, 1.5);
    // The scene file alone renders the same image.
    ASSERT_EQ(
        runLucent("render --scene " + quote(scenePath) + " -o " + quote(c.dir / "s.png")).exitCode,
        0);
    EXPECT_EQ(io::readPng(c.dir / "s.png").value().rgba, fused.rgba);
    // A style flag over the scene restyles its overlay: fully transparent is the plain image.
    const auto t = runLucent("render --scene " + quote(scenePath) + " --overlay-opacity 0 -o " +
                             quote(c.dir / "t.png"));
    ASSERT_EQ(t.exitCode, 0) << t.err;
    EXPECT_EQ(io::readPng(c.dir / "t.png").value().rgba, plain.rgba);
}

TEST(RenderOverlayCli, OverlayThatMissesTheVolumeWarnsAndRendersTheAnatomy) {
    HeadCase c;
    ASSERT_TRUE(io::writeNifti(blob(c.centre + Vec3d{0, 0, 900}), c.dir / "far.nii"));
    const auto r = runLucent(c.render + " --overlay " + quote(c.dir / "far.nii") + " -o " +
                             quote(c.dir / "f.png"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("does not overlap"), std::string::npos) << r.err;
    ASSERT_EQ(runLucent(c.render + " -o " + quote(c.dir / "p.png")).exitCode, 0);
    EXPECT_EQ(io::readPng(c.dir / "f.png").value().rgba, io::readPng(c.dir / "p.png").value().rgba);
}

TEST(RenderOverlayCli, BadOverlayOptionsAreOneLineErrors) {
    HeadCase c;
    const std::string base = c.render + " -o " + quote(c.dir / "x.png");
    const std::string with = base + " --overlay " + quote(c.pet);
    for (const std::string& extra :
         {with + " --overlay-colormap rainbow", with + " --overlay-range 5",
          with + " --overlay-range 8,3", with + " --overlay-range nan,3",
          with + " --overlay-range 1,2 --overlay-window 4,5", with + " --overlay-opacity 2",
          with + " --overlay-opacity -1", with + " --overlay-opacity nan",
          with + " --overlay-colormap two-sided --overlay-range -1,3", with + " --mode mip",
          base + " --overlay-range 1,2", base + " --overlay-opacity 0.5"}) {
        const auto r = runLucent(extra);
        EXPECT_EQ(r.exitCode, 1) << extra << ": " << r.err;
        EXPECT_EQ(cli_test::lineCount(r.err), 1) << r.err;
        EXPECT_NE(r.err.find("overlay"), std::string::npos) << r.err;
    }
    const auto missing = runLucent(base + " --overlay " + quote(c.dir / "none.nii"));
    EXPECT_EQ(missing.exitCode, 2) << missing.err;
    EXPECT_NE(missing.err.find("none.nii"), std::string::npos) << missing.err;
    // The overlay is an input: it cannot be the output.
    const auto same = runLucent(c.render + " --overlay " + quote(c.dir / "o.png") + " -o " +
                                quote(c.dir / "o.png"));
    EXPECT_NE(same.exitCode, 0);
    EXPECT_FALSE(std::filesystem::exists(c.dir / "x.png"));
}

TEST(RenderOverlayCli, HelpListsTheOverlayFlags) {
    const auto r = runLucent("render --help");
    ASSERT_EQ(r.exitCode, 0);
    for (const char* flag : {"--overlay ", "--overlay-range", "--overlay-window",
                             "--overlay-colormap", "--overlay-opacity"})
        EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
}

TEST(RenderOverlayCli, BenchTimesThePlainAndTheFusedRenderInOneRun) {
    HeadCase c;
    const auto r = runLucent("bench render " + quote(c.head) + " --size 64x64 --frames 2 --json" +
                             " --overlay " + quote(c.pet));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("\"plain_median_ms\""), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\"overlay_ratio\""), std::string::npos) << r.out;
}

}  // namespace
}  // namespace lucent
