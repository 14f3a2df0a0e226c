// Runs the `lucent` binary as a user would and checks exit codes, messages and --json output.
#include <gtest/gtest.h>
#include <support/test_support.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "cli_run.h"

namespace lucent {

using namespace cli_test;

TEST(Cli, MissingInputIsAUsageError) {
    RunResult r = runLucent("info");
    EXPECT_EQ(r.exitCode, 1);
}

TEST(Cli, NonexistentInputExitsTwoWithOneLineNamingIt) {
    RunResult r = runLucent("info /nonexistent/scan.nii");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("/nonexistent/scan.nii"), std::string::npos) << r.err;
}

TEST(Cli, PhantomInfoJsonHasTheContractKeys) {
    test::TempDir dir;
    const auto nii = dir / "head.nii.gz";
    RunResult made =
        runLucent("phantom " + quote(nii.string()) + " --dims 40,48,36 --spacing 2,2,2.5");
    ASSERT_EQ(made.exitCode, 0) << made.err;
    RunResult r = runLucent("info --json " + quote(nii.string()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["dims"], nlohmann::json({40, 48, 36}));
    EXPECT_NEAR(j["spacing"][2].get<double>(), 2.5, 1e-9);
    EXPECT_EQ(j["orientation"], "LPS");
    EXPECT_EQ(j["scalar_type"], "int16");
    EXPECT_EQ(j["range"][0].get<double>(), -1000);
    EXPECT_EQ(j["range"][1].get<double>(), 2000);
    ASSERT_EQ(j["direction"].size(), 3u);
    EXPECT_EQ(j["direction"][0], nlohmann::json({1.0, 0.0, 0.0}));
    for (const char* key : {"origin", "modality", "series"}) EXPECT_TRUE(j.contains(key)) << key;
}

TEST(Cli, ConvertNeverOverwritesItsInput) {
    test::TempDir dir;
    const auto nii = dir / "head.nii";
    ASSERT_EQ(runLucent("phantom " + quote(nii.string()) + " --dims 16,16,16").exitCode, 0);
    const std::string before = slurp(nii);
    RunResult r = runLucent("convert " + quote(nii.string()) + " " + quote(nii.string()));
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_EQ(slurp(nii), before);
}

// Bad options for slice, surface and render: exit 1 or 2, one line, and no output file.
TEST(Cli, BadSliceSurfaceAndRenderRequestsWriteNothing) {
    test::TempDir dir;
    const auto nii = dir / "head.nii.gz";
    ASSERT_EQ(
        runLucent("phantom " + quote(nii.string()) + " --dims 32,36,32 --spacing 4,4,4").exitCode,
        0);
    const std::string in = quote(nii.string());
    const auto out = [&](const char* name) { return dir / name; };
    const auto curve = dir / "one-point.json";
    std::ofstream(curve) << R"({"points": [[0, 0, 0]]})";
    struct Case {
        std::string args;
        std::filesystem::path output;
    };
    const std::vector<Case> cases = {
        {"slice " + in + " -o " + quote(out("a.png").string()) +
             " --plane oblique --normal 0,0,0 --point 0,0,0",
         out("a.png")},
        {"slice " + in + " -o " + quote(out("b.png").string()) +
             " --plane oblique --normal nan,0,1 --point 0,0,0",
         out("b.png")},
        {"slice " + in + " -o " + quote(out("c.png").string()) + " --plane axial --position 5000",
         out("c.png")},
        {"slice " + in + " -o " + quote(out("d.png").string()) + " --plane axial --index 999",
         out("d.png")},
        {"slice " + in + " -o " + quote(out("e.png").string()) + " --curve " +
             quote(curve.string()),
         out("e.png")},
        {"surface " + in + " -o " + quote(out("f.stl").string()) + " --iso 99999", out("f.stl")},
        {"render " + in + " -o " + quote(out("g.png").string()) + " --preset no-such-preset",
         out("g.png")},
        {"render " + in + " -o " + quote(out("h.png").string()) + " --sample-distance -1",
         out("h.png")},
        {"render " + in + " -o " + quote(out("i.png").string()) + " --gif " +
             quote(out("i.gif").string()),
         out("i.gif")},
    };
    for (const Case& c : cases) {
        RunResult r = runLucent(c.args);
        EXPECT_TRUE(r.exitCode == 1 || r.exitCode == 2)
            << c.args << " -> exit " << r.exitCode << ": " << r.err;
        EXPECT_GE(lineCount(r.err), 1) << c.args;
        EXPECT_LE(lineCount(r.err), 2) << c.args << ": " << r.err;
        EXPECT_FALSE(std::filesystem::exists(c.output)) << c.args << " wrote " << c.output;
    }
}

TEST(Cli, RenderWritesAPngOfTheRequestedSize) {
    test::TempDir dir;
    const auto nii = dir / "head.nii.gz";
    ASSERT_EQ(
        runLucent("phantom " + quote(nii.string()) + " --dims 32,36,32 --spacing 4,4,4").exitCode,
        0);
    const auto png = dir / "head.png";
    RunResult r =
        runLucent("render " + quote(nii.string()) + " -o " + quote(png.string()) + " --size 96x64");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::string bytes = slurp(png);
    ASSERT_GT(bytes.size(), 24u);
    EXPECT_EQ(bytes.substr(1, 3), "PNG");
    auto be32 = [&](std::size_t at) {
        return (unsigned(std::uint8_t(bytes[at])) << 24) |
               (unsigned(std::uint8_t(bytes[at + 1])) << 16) |
               (unsigned(std::uint8_t(bytes[at + 2])) << 8) | unsigned(std::uint8_t(bytes[at + 3]));
    };
    EXPECT_EQ(be32(16), 96u);  // IHDR width
    EXPECT_EQ(be32(20), 64u);  // IHDR height
}

// A turntable with --gif: the PNG frames and one GIF89a of the requested size.
TEST(Cli, TurntableWritesFramesAndAnAnimatedGif) {
    test::TempDir dir;
    const auto nii = dir / "head.nii.gz";
    ASSERT_EQ(
        runLucent("phantom " + quote(nii.string()) + " --dims 32,36,32 --spacing 4,4,4").exitCode,
        0);
    const auto frames = dir / "frames", gif = dir / "turn.gif";
    RunResult r = runLucent("render " + quote(nii.string()) + " -o " + quote(frames.string()) +
                            " --turntable 3 --size 40x30 --gif " + quote(gif.string()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const char* name : {"frame_000.png", "frame_001.png", "frame_002.png"}) {
        EXPECT_TRUE(std::filesystem::exists(frames / name)) << name;
    }
    const std::string bytes = slurp(gif);
    ASSERT_GT(bytes.size(), 13u);
    EXPECT_EQ(bytes.substr(0, 6), "GIF89a");
    EXPECT_EQ(unsigned(std::uint8_t(bytes[6])) | unsigned(std::uint8_t(bytes[7])) << 8,
              40u);  // width
    EXPECT_EQ(unsigned(std::uint8_t(bytes[8])) | unsigned(std::uint8_t(bytes[9])) << 8,
              30u);  // height
    // One image descriptor per frame: count the frames' graphic control blocks (21 F9 04).
    int controls = 0;
    for (std::size_t i = 0; i + 2 < bytes.size(); ++i) {
        controls += bytes[i] == '\x21' && bytes[i + 1] == '\xF9' && bytes[i + 2] == '\x04';
    }
    EXPECT_EQ(controls, 3);
}

// The Philips phantom's PatientID is "PLASTIC" (SOURCES.md): it must appear only on request.
TEST(Cli, PatientFieldsOnlyWithShowPhi) {
    LUCENT_REQUIRE_DATA(dir, "ct_head_phantom_philips_1mm_dicom");
    for (const char* flags : {"", "--json"}) {
        RunResult r = runLucent(std::string("info ") + flags + " " + quote(dir.string()));
        ASSERT_EQ(r.exitCode, 0) << r.err;
        EXPECT_EQ(r.out.find("PLASTIC"), std::string::npos) << flags;
        EXPECT_EQ(r.err.find("PLASTIC"), std::string::npos) << flags;
        RunResult phi =
            runLucent(std::string("info --show-phi ") + flags + " " + quote(dir.string()));
        ASSERT_EQ(phi.exitCode, 0) << phi.err;
        EXPECT_NE(phi.out.find("PLASTIC"), std::string::npos) << flags;
    }
}

TEST(Cli, EveryRobustnessFileLoadsOrIsRefusedWithOneLine) {
    LUCENT_REQUIRE_DATA(dir, "dicom_robustness");
    int loaded = 0, refused = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
        if (!entry.is_regular_file())
            continue;
        const std::string path = entry.path().string();
        RunResult r = runLucent("info " + quote(path));
        if (r.exitCode == 0) {
            ++loaded;
            continue;
        }
        ++refused;
        EXPECT_TRUE(r.exitCode == 2 || r.exitCode == 3)
            << path << " exit " << r.exitCode << ": " << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << path << ": " << r.err;
        EXPECT_NE(r.err.find(entry.path().filename().string()), std::string::npos)
            << path << ": " << r.err;
    }
    std::printf("dicom_robustness: %d loaded, %d refused\n", loaded, refused);
    EXPECT_GT(loaded, 0);
}

}  // namespace lucent
