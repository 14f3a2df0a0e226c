// OME-Zarr through the CLI as a user would: `convert` to a pyramid and back, `info` and
// `render` on it, `reconstruct -o X.ome.zarr`, and bad flags (exit 1) and files (exit 2/3).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/test_support.h"
#include "unit/cli/cli_run.h"
#include "unit/ultrasound/sequence_fixture.h"

namespace lucent::cli_test {
namespace {

namespace fs = std::filesystem;

TEST(OmeZarrCli, ConvertsToAPyramidAndBackUnchanged) {
    test::TempDir dir;
    const auto nii = dir / "p.nii.gz";
    ASSERT_EQ(
        runLucent("phantom " + quote(nii.string()) + " --dims 150,40,30 --spacing 1,2,3").exitCode,
        0);
    const auto zarr = dir / "p.ome.zarr";
    auto r = runLucent("convert " + quote(nii.string()) + " " + quote(zarr.string()) +
                       " --compression zlib");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(fs::exists(zarr / "1" / ".zarray"));
    r = runLucent("info " + quote(zarr.string()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("ome-zarr"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("150 x 40 x 30"), std::string::npos) << r.out;
    const auto back = dir / "back.nii";
    const auto orig = dir / "orig.nii";
    ASSERT_EQ(runLucent("convert " + quote(zarr.string()) + " " + quote(back.string())).exitCode,
              0);
    ASSERT_EQ(runLucent("convert " + quote(nii.string()) + " " + quote(orig.string())).exitCode, 0);
    EXPECT_EQ(slurp(back), slurp(orig));
    r = runLucent("render " + quote(zarr.string()) + " -o " + quote((dir / "r.png").string()) +
                  " --size 64x64");
    EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(OmeZarrCli, BadFlagsAndOutputs) {
    test::TempDir dir;
    const auto nii = dir / "p.nii";
    ASSERT_EQ(runLucent("phantom " + quote(nii.string()) + " --dims 16,16,16").exitCode, 0);
    const auto zarr = quote((dir / "p.ome.zarr").string());
    auto r = runLucent("convert " + quote(nii.string()) + " " + zarr + " --compression lzma");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("--compression"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "p.ome.zarr"));
    r = runLucent("convert " + quote(nii.string()) + " " + quote((dir / "q.nii").string()) +
                  " --compression zlib");
    EXPECT_EQ(r.exitCode, 1) << r.err;
    // A file in the way, and a folder of someone else's files, are never replaced.
    std::ofstream(dir / "file.ome.zarr") << "mine";
    r = runLucent("convert " + quote(nii.string()) + " " + quote((dir / "file.ome.zarr").string()));
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_EQ(slurp(dir / "file.ome.zarr"), "mine");
    // Output = input.
    ASSERT_EQ(runLucent("convert " + quote(nii.string()) + " " + zarr).exitCode, 0);
    r = runLucent("convert " + zarr + " " + zarr);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_TRUE(fs::exists(dir / "p.ome.zarr" / ".zattrs"));
}

TEST(OmeZarrCli, CorruptInputIsOneLineExitTwo) {
    test::TempDir dir;
    const auto nii = dir / "p.nii";
    ASSERT_EQ(runLucent("phantom " + quote(nii.string()) + " --dims 40,40,40").exitCode, 0);
    const auto zarr = dir / "p.ome.zarr";
    ASSERT_EQ(runLucent("convert " + quote(nii.string()) + " " + quote(zarr.string())).exitCode, 0);
    fs::resize_file(zarr / "0" / "0" / "0" / "0", 20);
    auto r = runLucent("info " + quote(zarr.string()));
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("0/0/0/0"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    std::ofstream(zarr / "0" / ".zarray") << R"({"zarr_format": 2, "shape": [40, 40, 40],
        "chunks": [40, 40, 40], "dtype": "<i2", "compressor": {"id": "brotli"}})";
    r = runLucent("info " + quote(zarr.string()));
    EXPECT_EQ(r.exitCode, 3) << r.err;
    EXPECT_NE(r.err.find("brotli"), std::string::npos) << r.err;
}

TEST(OmeZarrCli, ReconstructWritesOmeZarr) {
    test::TempDir dir;
    std::vector<ultrasound::test::SyntheticFrame> frames;
    for (int f = 0; f < 5; ++f) {
        ultrasound::test::SyntheticFrame frame{std::vector<std::uint8_t>(16 * 12, 60), {}};
        frame.probeToTracker.translation = {0, 0, 0.5 * f};
        frames.push_back(frame);
    }
    ultrasound::test::writeSequence(dir / "s.igs.mha", 16, 12, frames);
    const auto out = dir / "v.ome.zarr";
    const auto r = runLucent("reconstruct " + quote((dir / "s.igs.mha").string()) +
                             " --image-to-probe 0.5,0,0,0,0,0.5,0,0,0,0,0.5,0,0,0,0,1"
                             " --spacing 0.5 -o " +
                             quote(out.string()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto info = runLucent("info " + quote(out.string()));
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_NE(info.out.find("16 x 12 x 5"), std::string::npos) << info.out;
}

}  // namespace
}  // namespace lucent::cli_test
