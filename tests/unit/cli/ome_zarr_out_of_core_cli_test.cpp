// `lucent render` of an OME-Zarr larger than --max-memory: the finest level that fits by
// default (said on stderr), --full-resolution out of core (the in-memory image within float
// rounding), and one-line errors with exit 1 (flags) or 2 (files). `lucent phantom X.ome.zarr`
// writes the pyramid slab by slab.
#include <gtest/gtest.h>
#include <lucent/io/png_reader.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "support/test_support.h"
#include "unit/cli/cli_run.h"

namespace lucent::cli_test {
namespace {

namespace fs = std::filesystem;

int lines(const std::string& s) {
    return int(std::count(s.begin(), s.end(), '\n'));
}

struct Pyramid {
    test::TempDir dir;
    fs::path zarr;
};

// 256x256x160 int16 (20 MiB at level 0), written slab by slab.
const Pyramid& pyramid() {
    static Pyramid* p = [] {
        auto* py = new Pyramid;
        py->zarr = py->dir / "p.ome.zarr";
        const auto r = runLucent("phantom " + quote(py->zarr.string()) +
                                 " --dims 256,256,160 --spacing 0.9,0.9,1.4");
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return py;
    }();
    return *p;
}

TEST(OmeZarrOutOfCoreCli, FullResolutionMatchesTheInMemoryRender) {
    const Pyramid& p = pyramid();
    const auto mem = p.dir / "mem.png", ooc = p.dir / "ooc.png";
    const std::string common = quote(p.zarr.string()) + " --size 96x80 --preset ct-skin-bone";
    auto r = runLucent("render " + common + " -o " + quote(mem.string()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = runLucent("render " + common + " -o " + quote(ooc.string()) +
                  " --full-resolution --max-memory 52");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("out of core"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("slab 3 of"), std::string::npos) << r.err;
    const auto a = io::readPng(mem).value(), b = io::readPng(ooc).value();
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    int differing = 0, most = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) {
        const int d = std::abs(int(a.rgba[i]) - int(b.rgba[i]));
        differing += d > 0;
        most = std::max(most, d);
    }
    EXPECT_LE(most, 1);
    EXPECT_LE(differing, int(a.rgba.size() / 500));
}

TEST(OmeZarrOutOfCoreCli, DefaultRendersTheFinestLevelThatFits) {
    const Pyramid& p = pyramid();
    const auto out = p.dir / "level.png";
    auto r = runLucent("render " + quote(p.zarr.string()) + " --size 64x64 -o " +
                       quote(out.string()) + " --max-memory 48");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("rendering OME-Zarr level 1 of"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--full-resolution"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(out));
}

TEST(OmeZarrOutOfCoreCli, BadBudgetsAndCombinationsAreOneLineExitOne) {
    const Pyramid& p = pyramid();
    const auto out = p.dir / "bad.png";
    const std::string base =
        "render " + quote(p.zarr.string()) + " --size 64x64 -o " + quote(out.string());
    auto r = runLucent(base + " --full-resolution --max-memory 40");
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--max-memory"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("smallest slab"), std::string::npos) << r.err;
    r = runLucent(base + " --max-memory 20");
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("holds no level"), std::string::npos) << r.err;
    r = runLucent(base + " --save-scene " + quote((p.dir / "s.json").string()) +
                  " --full-resolution --max-memory 52");
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--save-scene"), std::string::npos) << r.err;
    r = runLucent(base + " --mode average --full-resolution --max-memory 52");
    EXPECT_EQ(r.exitCode, 3) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

TEST(OmeZarrOutOfCoreCli, MissingChunkIsFillAndTruncatedChunkIsExitTwo) {
    test::TempDir dir;
    const auto zarr = dir / "c.ome.zarr";
    auto r = runLucent("phantom " + quote(zarr.string()) + " --dims 256,256,160");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::string base =
        "render " + quote(zarr.string()) + " --size 64x64 --full-resolution --max-memory 52 -o ";
    // A missing chunk reads as the fill value.
    fs::remove(zarr / "0" / "1" / "1" / "1");
    r = runLucent(base + quote((dir / "missing.png").string()));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    // A truncated chunk: one line naming it, exit 2, no image.
    const fs::path chunk = zarr / "0" / "1" / "2" / "1";
    ASSERT_TRUE(fs::exists(chunk));
    fs::resize_file(chunk, fs::file_size(chunk) / 2);
    r = runLucent(base + quote((dir / "truncated.png").string()));
    EXPECT_EQ(r.exitCode, 2) << r.err;
    // Progress lines first, then the error on the last line.
    const std::string last = r.err.substr(r.err.rfind('\n', r.err.size() - 2) + 1);
    EXPECT_NE(last.find("1/2/1"), std::string::npos) << r.err;
    EXPECT_EQ(lines(last), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "truncated.png"));
}

TEST(OmeZarrOutOfCoreCli, PhantomPyramidFlags) {
    test::TempDir dir;
    auto r = runLucent("phantom " + quote((dir / "h.ome.zarr").string()) + " --dims 8,8,70000");
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find("65536"), std::string::npos) << r.err;
    r = runLucent("phantom " + quote((dir / "h.nii").string()) + " --dims 8,8,4096");
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find("2048"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lucent::cli_test
