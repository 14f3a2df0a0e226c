// `lucent render --turntable N --full-resolution` of an OME-Zarr larger than --max-memory:
// every frame out of core, the decoded chunks of one frame (and of a slab's overlap) reused
// from a cache within the budget, each frame equal to the in-memory turntable's within float
// rounding (as for one out-of-core image).
#include <gtest/gtest.h>
#include <lucent/io/png_reader.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <regex>

#include "support/test_support.h"
#include "unit/cli/cli_run.h"

namespace lucent::cli_test {
namespace {

namespace fs = std::filesystem;

// 256x256x400 int16 (50 MiB at level 0): out of core under --max-memory 80, which leaves
// 48 MiB for the slabs and the cache.
struct Pyramid {
    test::TempDir dir;
    fs::path zarr;
};

const Pyramid& pyramid() {
    static Pyramid* p = [] {
        auto* py = new Pyramid;
        py->zarr = py->dir / "p.ome.zarr";
        const auto r = runLucent("phantom " + quote(py->zarr.string()) +
                                 " --dims 256,256,400 --spacing 0.9,0.9,0.6");
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return py;
    }();
    return *p;
}

void expectNearlyEqual(const fs::path& a, const fs::path& b) {
    const auto x = io::readPng(a).value(), y = io::readPng(b).value();
    ASSERT_EQ(x.rgba.size(), y.rgba.size());
    int differing = 0, most = 0;
    for (std::size_t i = 0; i < x.rgba.size(); ++i) {
        const int d = std::abs(int(x.rgba[i]) - int(y.rgba[i]));
        differing += d > 0;
        most = std::max(most, d);
    }
    EXPECT_LE(most, 1) << a;
    EXPECT_LE(differing, int(x.rgba.size() / 500)) << a;
}

TEST(OmeZarrTurntableCli, FramesOutOfCoreMatchTheInMemoryTurntable) {
    const Pyramid& p = pyramid();
    const auto mem = p.dir / "mem", ooc = p.dir / "ooc";
    const std::string common =
        quote(p.zarr.string()) + " --size 96x80 --preset ct-skin-bone --turntable 8";
    auto r = runLucent("render " + common + " -o " + quote(mem.string()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = runLucent("render " + common + " -o " + quote(ooc.string()) +
                  " --full-resolution --max-memory 80 --gif " + quote((p.dir / "t.gif").string()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("out of core"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("a cache of decoded chunks"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(p.dir / "t.gif"));
    for (int f = 0; f < 8; ++f) {
        const std::string name = "frame_00" + std::to_string(f) + ".png";
        expectNearlyEqual(mem / name, ooc / name);
    }
    // Neighbouring views share passes over the volume (fewer passes than frames), slabs
    // share the chunks of their overlap through the cache, which stays within its share.
    const std::regex summary(
        R"(8 frames in (\d+) passes over the volume; (\d+) chunks not in the cache \(read\), )"
        R"((\d+) found there \(at most (\d+) MiB held\))");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.err, m, summary)) << r.err;
    EXPECT_LT(std::stoi(m[1]), 8) << r.err;
    EXPECT_GE(std::stoi(m[1]), 2) << r.err;
    EXPECT_GT(std::stoll(m[3]), std::stoll(m[2])) << r.err;  // more found than read
    EXPECT_LE(std::stoll(m[4]), 24) << r.err;                // half of those 48 MiB
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1 + 8 + 1) << r.err;
}

TEST(OmeZarrTurntableCli, BadTurntablesOutOfCoreAreOneLine) {
    const Pyramid& p = pyramid();
    const std::string base = "render " + quote(p.zarr.string()) +
                             " --size 64x64 --full-resolution --max-memory 80 -o " +
                             quote((p.dir / "bad").string());
    for (const char* value : {"0", "-1", "3601", "nan"}) {
        auto r = runLucent(base + " --turntable " + value);
        EXPECT_EQ(r.exitCode, 1) << value << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << value << r.err;
        EXPECT_NE(r.err.find("--turntable"), std::string::npos) << value << r.err;
    }
    EXPECT_FALSE(fs::exists(p.dir / "bad"));
    // An output that cannot be a folder fails in one line, before any slab is read.
    auto out = runLucent("render " + quote(p.zarr.string()) +
                         " --size 64x64 --full-resolution --max-memory 80 --turntable 2 -o "
                         "/dev/full/frames");
    EXPECT_EQ(out.exitCode, 2) << out.err;
    EXPECT_EQ(lineCount(out.err), 1) << out.err;
    EXPECT_NE(out.err.find("/dev/full"), std::string::npos) << out.err;
    // Too small a budget for the slabs with the cache's share taken: one line naming it.
    auto r = runLucent(base + " --turntable 2 --max-memory 36");
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--max-memory"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lucent::cli_test
