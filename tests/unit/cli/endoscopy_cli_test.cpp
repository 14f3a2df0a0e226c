// `lucent render --endoscopy`: a view from inside a synthetic air tube, an eye outside the
// volume, a fly-through along a bent tube (frames, GIF, warnings), and bad inputs.
#include <gtest/gtest.h>
#include <lucent/io/nifti.h>
#include <lucent/io/png_reader.h>

#include <cmath>
#include <fstream>
#include <tuple>

#include "cli_run.h"

namespace lucent {
namespace {

using cli_test::quote;
using cli_test::runLucent;

// Tissue at 40 HU, 1 mm voxels, x, y in -23.5..23.5, z in 0..95, with an air tube (-1000 HU,
// radius 6 mm) along z at x = y = 0 that turns a quarter circle (radius 20 mm) towards +x
// at z = 40: it ends at x = 20, z = 60, running along +x there.
void writeBentTube(const std::filesystem::path& path) {
    VolumeGeometry g;
    g.dims = {48, 48, 96};
    g.originMm = {-23.5, -23.5, 0};
    Volume v = Volume::create(g, VoxelType::Int16).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k)
        for (std::int64_t j = 0; j < g.dims.y; ++j)
            for (std::int64_t i = 0; i < g.dims.x; ++i) {
                const Vec3d p = w.apply({double(i), double(j), double(k)});
                double toAxis = 0;
                if (p.z <= 40) {
                    toAxis = std::hypot(p.x, p.y);
                } else {
                    // The arc about (20, y, 40) in the x-z plane, then nothing beyond it.
                    const double a = std::atan2(p.z - 40, 20 - p.x);
                    toAxis = a >= 0 && a <= M_PI / 2
                                 ? std::hypot(std::hypot(p.x - 20, p.z - 40) - 20, p.y)
                                 : 1e9;
                }
                v.setValue(i, j, k, toAxis < 6 ? -1000 : 40);
            }
    ASSERT_TRUE(io::writeNifti(v, path));
}

void writeText(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path) << text;
}

double luminance(const io::RgbaImage& img, int x, int y) {
    const std::uint8_t* p =
        &img.rgba[4 * (std::size_t(y) * std::size_t(img.width) + std::size_t(x))];
    return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
}

double meanLuminance(const io::RgbaImage& img, int x0, int y0, int size) {
    double sum = 0;
    for (int y = y0; y < y0 + size; ++y)
        for (int x = x0; x < x0 + size; ++x) sum += luminance(img, x, y);
    return sum / (size * size);
}

struct EndoscopyCliTest : ::testing::Test {
    void SetUp() override { writeBentTube(tube); }
    test::TempDir dir;
    std::filesystem::path tube = dir / "tube.nii";
};

TEST_F(EndoscopyCliTest, AViewFromInsideShowsTheWallAllRoundAndTheBendAhead) {
    const auto out = dir / "view.png";
    const auto r =
        runLucent("render " + quote(tube) +
                  " --endoscopy --eye 0,0,5 --look-at 0,0,30 --size 96x96 -o " + quote(out));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
    const auto img = io::readPng(out).value();
    ASSERT_EQ(img.width, 96);
    const int n = 96, s = 12;
    const double centre = meanLuminance(img, n / 2 - s / 2, n / 2 - s / 2, s);
    for (const auto& [x, y] : {std::pair{n / 2 - s / 2, 0}, std::pair{n / 2 - s / 2, n - s},
                               std::pair{0, n / 2 - s / 2}, std::pair{n - s, n / 2 - s / 2}}) {
        const double border = meanLuminance(img, x, y, s);
        EXPECT_GT(border, 50.0) << x << "," << y;    // a lit wall
        EXPECT_GT(border, centre) << x << "," << y;  // nearer than what lies ahead
    }
}

TEST_F(EndoscopyCliTest, AnEyeOutsideTheVolumeIsAnOrdinaryPerspectiveViewWithANote) {
    const auto out = dir / "outside.png";
    const auto r =
        runLucent("render " + quote(tube) +
                  " --endoscopy --eye 0,-150,48 --look-at 0,0,48 --size 64x64 -o " + quote(out));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("outside the volume: an ordinary perspective view"), std::string::npos)
        << r.err;
    const auto img = io::readPng(out).value();
    EXPECT_EQ(img.rgba[0], 0);                // a corner misses the volume: background
    EXPECT_GT(luminance(img, 32, 32), 40.0);  // the volume's side, lit tissue
}

TEST_F(EndoscopyCliTest, AnEyeInTissueWarns) {
    const auto r = runLucent("render " + quote(tube) +
                             " --endoscopy --eye 15,15,5 --look-at 15,15,30 --size 32x32 -o " +
                             quote(dir / "tissue.png"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("--eye 15.0,15.0,5.0 is inside tissue"), std::string::npos) << r.err;
}

TEST_F(EndoscopyCliTest, AFlyThroughWritesNFramesAndAGifAndSavesItsScene) {
    const auto path = dir / "path.json";
    auto c =
        runLucent("centerline " + quote(tube) + " --from 0,0,3 --to 19,0,60 -o " + quote(path));
    ASSERT_EQ(c.exitCode, 0) << c.err;
    const auto frames = dir / "frames";
    const auto gif = dir / "fly.gif";
    const auto scene = dir / "scene.json";
    const auto r = runLucent("render " + quote(tube) + " --endoscopy --fly " + quote(path) +
                             " --frames 12 --size 48x48 -o " + quote(frames) + " --gif " +
                             quote(gif) + " --save-scene " + quote(scene));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
    int count = 0;
    for (const auto& e : std::filesystem::directory_iterator(frames)) {
        EXPECT_EQ(e.path().extension(), ".png");
        ++count;
    }
    EXPECT_EQ(count, 12);
    EXPECT_TRUE(std::filesystem::exists(frames / "frame_011.png"));
    std::ifstream in(gif, std::ios::binary);
    char magic[6] = {};
    in.read(magic, 6);
    EXPECT_EQ(std::string(magic, 6), "GIF89a");
    // The scene records the fly-through and the endoscopy appearance: rendering it gives the
    // same frames (endoscopy_scene_test.cpp has more).
    const auto again = dir / "again";
    const auto s = runLucent("render --scene " + quote(scene) + " -o " + quote(again));
    ASSERT_EQ(s.exitCode, 0) << s.err;
    EXPECT_EQ(cli_test::slurp(again / "frame_000.png"), cli_test::slurp(frames / "frame_000.png"));
    EXPECT_EQ(cli_test::slurp(again / "frame_011.png"), cli_test::slurp(frames / "frame_011.png"));
}

TEST_F(EndoscopyCliTest, APathOutsideTheVolumeOrThroughTissueWarnsNamingTheFirstBadFrame) {
    const auto outside = dir / "outside.json";
    writeText(outside, R"({"points": [[0, 0, 5], [0, 0, 30], [0, 0, 200]]})");
    auto r = runLucent("render " + quote(tube) + " --endoscopy --fly " + quote(outside) +
                       " --frames 10 --size 16x16 -o " + quote(dir / "f1"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // Frame 3 (z = 70) is past the bend, in tissue; frame 5 (z = 113) above the volume.
    EXPECT_NE(r.err.find("frame 3 of 10 (frame_003.png, at 0.0, 0.0, 70.0) is inside tissue"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("frame 5 of 10 (frame_005.png, at 0.0, 0.0, 113.3) is outside the volume"),
              std::string::npos)
        << r.err;
    const auto tissue = dir / "tissue.json";
    writeText(tissue, R"({"points": [[0, 0, 5], [0, 0, 80]]})");  // past the bend: tissue
    r = runLucent("render " + quote(tube) + " --endoscopy --fly " + quote(tissue) +
                  " --frames 8 --size 16x16 -o " + quote(dir / "f2"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("is inside tissue"), std::string::npos) << r.err;
    EXPECT_EQ(cli_test::lineCount(r.err), 1) << r.err;
}

TEST_F(EndoscopyCliTest, BadInputsAreRefusedWithOneLineNamingTheFlagOrFile) {
    const auto path = dir / "path.json";
    writeText(path, R"({"points": [[0, 0, 5], [0, 0, 30]]})");
    const auto empty = dir / "empty.json";
    writeText(empty, R"({"points": []})");
    const std::string in = "render " + quote(tube) + " ";
    const std::string png = " -o " + quote(dir / "x.png");
    const std::string folder = " -o " + quote(dir / "frames");
    // Flag values are usage errors (exit 1), files that cannot be used invalid input (exit 2),
    // as DESIGN.md's contract says.
    const std::vector<std::tuple<std::string, std::string, int>> cases = {
        {in + "--endoscopy" + png, "--endoscopy needs --eye", 1},
        {in + "--endoscopy --eye 0,0,5" + png, "--endoscopy needs --eye", 1},
        {in + "--eye 0,0,5 --look-at 0,0,9" + png, "need --endoscopy", 1},
        {in + "--endoscopy --eye 0,0,5 --look-at 0,0,5" + png, "different points", 1},
        {in + "--endoscopy --eye 1e308,0,5 --look-at -1e308,0,5" + png, "finite distance", 1},
        {in + "--endoscopy --eye nan,0,5 --look-at 0,0,9" + png, "--eye", 1},
        {in + "--endoscopy --eye 0,0 --look-at 0,0,9" + png, "--eye", 1},
        {in + "--endoscopy --eye 0,0,5 --look-at 0,0,9 --up 0,0,0" + png, "--up", 1},
        {in + "--endoscopy --eye 0,0,5 --look-at 0,0,9 --up 0,0,1" + png, "--up", 1},
        {in + "--endoscopy --eye 0,0,5 --look-at 0,0,9 --view-angle 175" + png, "--view-angle", 1},
        {in + "--endoscopy --eye 0,0,5 --look-at 0,0,9 --parallel" + png, "--parallel", 1},
        {in + "--endoscopy --eye 0,0,5 --look-at 0,0,9 --zoom 2" + png, "--zoom does not apply", 1},
        {in + "--endoscopy --fly " + quote(path) + " --frames 3 --view left" + folder,
         "--view does not apply", 1},
        {in + "--endoscopy --eye 0,0,5 --look-at 0,0,9 --frames 3" + png, "--frames", 1},
        {in + "--endoscopy --eye 0,0,5 --look-at 0,0,9 --turntable 3" + folder, "--turntable", 1},
        {in + "--endoscopy --fly " + quote(path) + folder, "--frames", 1},
        {in + "--endoscopy --fly " + quote(path) + " --frames 0" + folder, "--frames", 1},
        {in + "--endoscopy --fly " + quote(path) + " --frames -1" + folder, "--frames", 1},
        {in + "--endoscopy --fly " + quote(path) + " --frames 99999" + folder, "--frames", 1},
        {in + "--endoscopy --fly " + quote(path) + " --frames 3 --look-ahead 0" + folder,
         "--look-ahead", 1},
        {in + "--endoscopy --fly " + quote(path) + " --frames 3 --look-ahead nan" + folder,
         "--look-ahead", 1},
        {in + "--endoscopy --fly " + quote(path) + " --frames 3 --eye 0,0,5" + folder, "--eye", 1},
        {in + "--fly " + quote(path) + " --frames 3" + folder, "need --endoscopy", 1},
        {in + "--endoscopy --fly " + quote(dir / "missing.json") + " --frames 3" + folder,
         "missing.json", 2},
        {in + "--endoscopy --fly " + quote(empty) + " --frames 3" + folder, "two distinct points",
         2},
        {in + "--endoscopy --fly " + quote(tube) + " --frames 3" + folder, "tube.nii", 2},
        {in + "--endoscopy --eye 0,0,5 --look-at 0,0,9 --gif " + quote(dir / "a.gif") + png,
         "--gif", 1},
        {in + "--endoscopy --fly " + quote(path) + " --frames 3 -o " + quote(path), "path.json", 1},
    };
    for (const auto& [args, message, code] : cases) {
        const auto r = runLucent(args);
        EXPECT_EQ(r.exitCode, code) << args << "\n" << r.err;
        EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
        EXPECT_EQ(cli_test::lineCount(r.err), 1) << args << "\n" << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "frames"));
}

TEST_F(EndoscopyCliTest, ADeviceThatIsFullFailsTheFlyThroughCleanly) {
    const auto path = dir / "path.json";
    writeText(path, R"({"points": [[0, 0, 5], [0, 0, 30]]})");
    const auto r =
        runLucent("render " + quote(tube) + " --endoscopy --fly " + quote(path) +
                  " --frames 2 --size 16x16 -o " + quote(dir / "frames") + " --gif /dev/full");
    EXPECT_NE(r.exitCode, 0);
    EXPECT_FALSE(std::filesystem::exists(dir / "frames"));
}

}  // namespace
}  // namespace lucent
