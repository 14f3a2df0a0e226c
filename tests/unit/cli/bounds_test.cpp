// Options and text inputs that used to hang, exhaust memory or be accepted without sense
// (issue 12: items 5, 7, 9, 12, 14 and 15). Every run has a deadline, so a regression fails
// instead of hanging the suite, and reports the child's peak RSS.
#include <gtest/gtest.h>
#include <lucent/io/png_reader.h>
#include <signal.h>
#include <support/test_support.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "cli_run.h"

namespace lucent {

using namespace cli_test;

namespace {

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

void writeText(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

// A small CT head phantom every test renders or slices.
class Bounds : public ::testing::Test {
protected:
    void SetUp() override {
        ASSERT_EQ(
            runLucent("phantom " + quote(phantom.string()) + " --dims 24,24,24 --spacing 2,2,2")
                .exitCode,
            0);
    }
    std::string render(const std::string& extra) {
        return "render " + quote(phantom.string()) + " --size 32x32 -o " +
               quote((dir / "out.png").string()) + " " + extra;
    }
    std::string slice(const std::string& extra) {
        return "slice " + quote(phantom.string()) + " -o " + quote((dir / "out.png").string()) +
               " " + extra;
    }
    // Exit code, exactly one line, naming `name`, within the deadline.
    void expectRefused(const BoundedRun& r,
                       int code,
                       const std::string& name,
                       const std::string& what = "") {
        EXPECT_FALSE(r.timedOut) << "still running after the deadline: " << r.err;
        EXPECT_EQ(r.exitCode, code) << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_TRUE(contains(r.err, "lucent: ")) << r.err;
        EXPECT_TRUE(contains(r.err, name)) << r.err;
        if (!what.empty()) {
            EXPECT_TRUE(contains(r.err, what)) << r.err;
        }
    }
    test::TempDir dir;
    std::filesystem::path phantom = dir / "head.nii";
};

}  // namespace

// Item 5: a ray step of 1e-9 mm was 30 hours of work.
TEST_F(Bounds, TinySampleDistanceIsRefusedAtOnce) {
    for (const char* step : {"1e-9", "1e-6"}) {
        const BoundedRun r = runBounded(render(std::string("--sample-distance ") + step));
        expectRefused(r, 1, "--sample-distance", "samples per ray");
        EXPECT_LT(r.seconds, 10);
        EXPECT_FALSE(std::filesystem::exists(dir / "out.png"));
    }
    // A fine but sensible step still renders.
    EXPECT_EQ(runBounded(render("--sample-distance 0.05")).exitCode, 0);
}

TEST_F(Bounds, SampleDistanceInASceneFileIsBoundedToo) {
    ASSERT_EQ(runBounded(render("--save-scene " + quote((dir / "s.json").string()))).exitCode, 0);
    auto scene = nlohmann::json::parse(slurp(dir / "s.json"));
    scene["quality"]["sampleDistanceMm"] = 1e-9;
    writeText(dir / "tiny.json", scene.dump());
    const BoundedRun r = runBounded("render --scene " + quote((dir / "tiny.json").string()) +
                                    " -o " + quote((dir / "t.png").string()));
    expectRefused(r, 1, "sample", "samples per ray");
}

// Item 12: --turntable 0 wrote one PNG at the folder path.
TEST_F(Bounds, TurntableZeroIsRefused) {
    const auto folder = dir / "frames";
    const BoundedRun r = runBounded("render " + quote(phantom.string()) +
                                    " --size 16x16 --turntable 0 -o " + quote(folder.string()));
    expectRefused(r, 1, "--turntable");
    EXPECT_FALSE(std::filesystem::exists(folder));
}

// Item 12: inf and 1e300 overflowed to a 0-byte limit; nan passed.
TEST_F(Bounds, MaxMemoryMustBeFiniteAndSensible) {
    for (const char* v : {"inf", "nan", "1e300", "-5", "0"}) {
        expectRefused(runBounded(render(std::string("--max-memory ") + v)), 1, "--max-memory");
    }
    EXPECT_EQ(runBounded(render("--max-memory 64")).exitCode, 0);
}

// Item 7: /dev/zero and /dev/urandom read until memory ran out; a FIFO blocked for ever; a
// folder was "not valid JSON".
TEST_F(Bounds, TextInputsThatAreNotRegularFilesAreRefusedPromptly) {
    const auto fifo = dir / "fifo.json";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    for (const std::string& input :
         std::vector<std::string>{"/dev/zero", "/dev/urandom", fifo.string()}) {
        for (const std::string option : {"--tf", "--scene"}) {
            const BoundedRun r = runBounded(render(option + " " + quote(input)));
            expectRefused(r, 2, input, "not a regular file");
            EXPECT_LT(r.peakRssMb, 200) << option << " " << input;
        }
        const BoundedRun curve = runBounded(slice("--curve " + quote(input)));
        expectRefused(curve, 2, input, "not a regular file");
    }
    const BoundedRun folder = runBounded(render("--tf " + quote(dir.path().string())));
    expectRefused(folder, 2, dir.path().string(), "is a folder");
}

TEST_F(Bounds, TextInputsOverSixteenMebibytesAreRefusedWithoutReadingThem) {
    const auto big = dir / "big.json";
    { std::ofstream(big) << "{}"; }
    std::filesystem::resize_file(
        big, (std::uintmax_t(64) << 20));  // sparse: reading it would take 64 MiB
    const BoundedRun r = runBounded(render("--tf " + quote(big.string())));
    expectRefused(r, 2, big.string(), "16 MiB");
    EXPECT_LT(r.peakRssMb, 60);
}

// Item 15: duplicate keys, trailing garbage and points going backwards were accepted.
TEST_F(Bounds, MalformedTransferFunctionJsonIsRefusedSayingWhatIsWrong) {
    struct Case {
        std::string json, says;
    };
    for (
        const Case& c :
        {Case{R"({"scalarOpacity": [[0, 0], [100, 1]]} trailing)", "not valid JSON"},
         Case{R"({"scalarOpacity": [[0, 0], [100, 1]], "scalarOpacity": [[0, 1]]})",
              "duplicate key \"scalarOpacity\""},
         Case{
             R"({"scalarOpacity": [[0, 0], [100, 1]], "shading": {"ambient": 0.1, "ambient": 0.2}})",
             "duplicate key \"ambient\""},
         Case{R"({"scalarOpacity": [[0, 0], [200, 1], [100, 0.5]]})", "increasing order"},
         Case{R"({"scalarOpacity": [[0, 0], [100, 1]], "color": [[0, 1, 1, 1], [0, 0, 0, 0]]})",
              "increasing order"},
         Case{std::string(100, '[') + std::string(100, ']'), "nested"}}) {
        const auto tf = dir / "tf.json";
        writeText(tf, c.json);
        expectRefused(runBounded(render("--tf " + quote(tf.string()))), 2, tf.string(), c.says);
    }
}

TEST_F(Bounds, MalformedSceneAndCurveJsonAreRefused) {
    ASSERT_EQ(runBounded(render("--save-scene " + quote((dir / "s.json").string()))).exitCode, 0);
    const std::string saved = slurp(dir / "s.json");
    writeText(dir / "trailing.json", saved + "}");
    expectRefused(runBounded(render("--scene " + quote((dir / "trailing.json").string()))), 2,
                  "trailing.json", "not valid JSON");
    std::string dup = saved;
    dup.insert(dup.find('{') + 1, "\"mode\": \"mip\",");  // "mode" is in the saved scene too
    writeText(dir / "dup.json", dup);
    expectRefused(runBounded(render("--scene " + quote((dir / "dup.json").string()))), 2,
                  "dup.json", "duplicate key \"mode\"");

    writeText(dir / "curve.json", R"({"points": [[0, 0, 0], [0, 0, 10]], "points": []})");
    expectRefused(runBounded(slice("--curve " + quote((dir / "curve.json").string()))), 2,
                  "curve.json", "duplicate key");
    writeText(dir / "curve2.json", R"([[0, 0, 0], [0, 0, 10]] [])");
    expectRefused(runBounded(slice("--curve " + quote((dir / "curve2.json").string()))), 2,
                  "curve2.json", "not valid JSON");
}

// Item 15: --pixel-spacing 0 and other zero, negative or non-finite values that mean nothing.
TEST_F(Bounds, SenselessNumbersAreRefusedNamingTheOption) {
    const auto curve = dir / "c.json";
    writeText(curve, R"([[0, 0, -10], [0, 0, 10]])");
    struct Case {
        std::string args, option;
    };
    const std::vector<Case> cases = {
        {slice("--pixel-spacing 0"), "--pixel-spacing"},
        {slice("--pixel-spacing nan"), "--pixel-spacing"},
        {slice("--pixel-spacing 1e-6"), "pixel"},
        {slice("--slab -1"), "--slab"},
        {slice("--slab inf"), "--slab"},
        {slice("--fraction nan"), "fraction"},
        {slice("--position inf"), "position"},
        {slice("--window nan --level 0"), "window"},
        {slice("--curve " + quote(curve.string()) + " --width 0"), "--width"},
        {slice("--curve " + quote(curve.string()) + " --width nan"), "--width"},
        {render("--zoom 0"), "--zoom"},
        {render("--dolly inf"), "--dolly"},
        {render("--azimuth nan"), "finite"},
        {render("--view-angle 0"), "view angle"},
        {render("--specular-power nan"), "--specular-power"},
        {render("--early-termination 0"), "--early-termination"},
        {render("--sample-distance -1"), "--sample-distance"},
        {render("--sample-distance nan"), "--sample-distance"},
        {render("--sample-distance 1e300"), "--sample-distance"},
        {render("--shift inf"), "--shift"},
        {render("--crop 0,1e30,0,5,0,5"), "--crop"},
        {render("--threads -3"), "--threads"},
        {"surface " + quote(phantom.string()) + " --iso nan -o " + quote((dir / "m.stl").string()),
         "--iso"},
        {"surface " + quote(phantom.string()) + " --iso 300 --decimate 0 -o " +
             quote((dir / "m.stl").string()),
         "--decimate"},
        {"surface " + quote(phantom.string()) + " --iso 300 --smooth -1 -o " +
             quote((dir / "m.stl").string()),
         "--smooth"},
        {"phantom " + quote((dir / "p.nii").string()) + " --dims 2048,2048,2048", "--dims"},
        {"phantom " + quote((dir / "p.nii").string()) + " --spacing nan,1,1", "--spacing"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.args);
        expectRefused(runBounded(c.args), 1, c.option);
    }
}

// Item 9: a noise volume made 56 M triangles and 2.2 GB RSS under --max-memory 20.
TEST_F(Bounds, SurfaceOfNoiseStaysUnderMaxMemory) {
    const int n = 96;
    std::vector<std::uint8_t> noise(std::size_t(n) * n * n);
    std::mt19937 rng(12);
    for (auto& v : noise) v = std::uint8_t(rng() & 0xff);
    const auto raw = dir / "noise.raw";
    std::ofstream(raw, std::ios::binary)
        .write(reinterpret_cast<const char*>(noise.data()), std::streamsize(noise.size()));
    const auto stl = dir / "noise.stl";
    const BoundedRun r =
        runBounded("surface " + quote(raw.string()) +
                       " --raw-dims 96,96,96 --raw-type uint8 --spacing 1,1,1 --iso 128 "
                       "--max-memory 20 -o " +
                       quote(stl.string()),
                   60);
    expectRefused(r, 2, raw.string(), "triangles");
    EXPECT_TRUE(contains(r.err, "--max-memory")) << r.err;
    // 20 MiB for the volume and mesh plus the program itself; unbounded it peaks near 130 MB.
    EXPECT_LT(r.peakRssMb, 40) << r.err;
    EXPECT_FALSE(std::filesystem::exists(stl));
}

TEST_F(Bounds, SurfaceWithRoomForTheMeshSucceedsUnderMaxMemory) {
    const int n = 32;
    std::vector<std::uint8_t> noise(std::size_t(n) * n * n);
    std::mt19937 rng(7);
    for (auto& v : noise) v = std::uint8_t(rng() & 0xff);
    const auto raw = dir / "small.raw";
    std::ofstream(raw, std::ios::binary)
        .write(reinterpret_cast<const char*>(noise.data()), std::streamsize(noise.size()));
    const BoundedRun r =
        runBounded("surface " + quote(raw.string()) +
                       " --raw-dims 32,32,32 --raw-type uint8 --spacing 1,1,1 --iso 128 "
                       "--max-memory 64 -o " +
                       quote((dir / "small.stl").string()),
                   60);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_LT(r.peakRssMb, 64 + 20);
}

// Item 12: --elevation 90 gave a nearly blank image and a scene with viewUp [0,0,0].
TEST_F(Bounds, ElevationNinetyIsTheSuperiorViewAndItsSceneReloads) {
    const auto e90 = dir / "e90.png", sup = dir / "sup.png", again = dir / "again.png",
               front = dir / "front.png";
    const auto scene = dir / "e90.json";
    const std::string base = "render " + quote(phantom.string()) + " --size 48x48 --no-jitter ";
    ASSERT_EQ(runBounded(base + "--elevation 90 --save-scene " + quote(scene.string()) + " -o " +
                         quote(e90.string()))
                  .exitCode,
              0);
    // Rising over the head from the front: the back of the head ends up at the top, which is
    // the superior view turned by 180 degrees.
    ASSERT_EQ(runBounded(base + "--view superior --roll 180 -o " + quote(sup.string())).exitCode,
              0);
    ASSERT_EQ(runBounded(base + "-o " + quote(front.string())).exitCode, 0);
    auto a = io::readPng(e90), b = io::readPng(sup), f = io::readPng(front);
    ASSERT_TRUE(a && b && f);
    ASSERT_EQ(a->rgba.size(), b->rgba.size());
    int maxDiff = 0, lit = 0, litFront = 0;
    for (std::size_t i = 0; i < a->rgba.size(); ++i)
        maxDiff = std::max(maxDiff, std::abs(int(a->rgba[i]) - int(b->rgba[i])));
    for (std::size_t i = 0; i < a->rgba.size(); i += 4) {
        lit += a->rgba[i] > 20;
        litFront += f->rgba[i] > 20;
    }
    EXPECT_LE(maxDiff, 1);
    EXPECT_GT(lit, litFront / 2) << "the elevation-90 image is nearly blank";

    const auto j = nlohmann::json::parse(slurp(scene));
    const auto up = j["camera"]["viewUp"];
    EXPECT_GT(std::hypot(up[0].get<double>(), up[1].get<double>(), up[2].get<double>()), 0.5) << up;
    const BoundedRun reload =
        runBounded("render --scene " + quote(scene.string()) + " -o " + quote(again.string()));
    ASSERT_EQ(reload.exitCode, 0) << reload.err;
    EXPECT_EQ(slurp(again), slurp(e90));

    // 270 and -90 look up from below: the inferior view.
    const auto e270 = dir / "e270.png", inf = dir / "inf.png";
    ASSERT_EQ(runBounded(base + "--elevation 270 -o " + quote(e270.string())).exitCode, 0);
    ASSERT_EQ(runBounded(base + "--view inferior -o " + quote(inf.string())).exitCode, 0);
    auto c = io::readPng(e270), d = io::readPng(inf);
    ASSERT_TRUE(c && d);
    maxDiff = 0;
    for (std::size_t i = 0; i < c->rgba.size(); ++i)
        maxDiff = std::max(maxDiff, std::abs(int(c->rgba[i]) - int(d->rgba[i])));
    EXPECT_LE(maxDiff, 1);
}

// Item 12: a float volume with NaN or Inf failed with "background value must be finite".
TEST_F(Bounds, SlicesOfVolumesWithNanAndInfWork) {
    const int n = 8;
    std::vector<float> v(std::size_t(n) * n * n);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = float(i % 100);
    const std::size_t mid = std::size_t(n) * n * (n / 2);  // the axial slice at index 4
    v[mid + 0] = std::numeric_limits<float>::quiet_NaN();
    v[mid + 1] = std::numeric_limits<float>::infinity();
    v[mid + 2] = -std::numeric_limits<float>::infinity();
    const auto raw = dir / "f.raw";
    std::ofstream(raw, std::ios::binary)
        .write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * 4));
    const auto png = dir / "f.png", mha = dir / "f.mha";
    const std::string in =
        quote(raw.string()) + " --raw-dims 8,8,8 --raw-type float32 --spacing 1,1,1 ";
    const BoundedRun r =
        runBounded("slice " + in + "--index 4 --interp nearest -o " + quote(png.string()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto img = io::readPng(png);
    ASSERT_TRUE(img);
    ASSERT_EQ(img->width, 8);
    // Radiological display: patient right (voxel x = 0) is on the image's left... either way
    // the NaN voxel is black, +inf white and -inf black, the finite values in between.
    std::vector<int> row;
    for (int x = 0; x < img->width; ++x) row.push_back(img->rgba[std::size_t(x) * 4]);
    const bool flipped = row[0] != 0;
    auto at = [&](int voxelX) {
        return row[std::size_t(flipped ? img->width - 1 - voxelX : voxelX)];
    };
    EXPECT_EQ(at(0), 0);
    EXPECT_EQ(at(1), 255);
    EXPECT_EQ(at(2), 0);
    EXPECT_GT(at(5), 0);
    EXPECT_LT(at(5), 255);
    EXPECT_EQ(runBounded("slice " + in + "--slab 4 -o " + quote(png.string())).exitCode, 0);
    EXPECT_EQ(runBounded("slice " + in + "--index 4 -o " + quote(mha.string())).exitCode, 0);
}

}  // namespace lucent
