// Short of memory for the bricked copy (issue 20, item 2), the renderer reads the volume's own
// layout with the same SIMD kernels: turntables (the Renderer path that builds the copy) and
// `bench render` give the same bytes as with memory to spare, in every mode.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace lucent::cli_test {
namespace {

namespace fs = std::filesystem;

// Runs lucent with LUCENT_AVAILABLE_MEMORY_MB set (the hook availableMemoryBytes() reads).
RunResult runWithAvailable(const char* mib, const std::string& args) {
    ::setenv("LUCENT_AVAILABLE_MEMORY_MB", mib, 1);
    RunResult r = runLucent(args);
    ::unsetenv("LUCENT_AVAILABLE_MEMORY_MB");
    return r;
}

TEST(MemoryShortRenderCli, TurntablesWithoutTheBrickedCopyAreByteIdentical) {
    test::TempDir dir;
    const auto nii = dir / "head.nii";
    ASSERT_EQ(runLucent("phantom " + quote(nii.string()) + " --dims 72,64,56").exitCode, 0);
    // 0.6 MiB holds the volume (504 KiB) but not its bricked copy (1.67x) with room to spare.
    RunResult info = runWithAvailable("0.6", "info --json " + quote(nii.string()));
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_FALSE(nlohmann::json::parse(info.out)["render_memory"]["bricked"].get<bool>());
    for (const char* mode : {"composite", "mip", "minip", "isosurface"}) {
        const std::string args = "render " + quote(nii.string()) +
                                 " --size 80x72 --turntable 3 --mode " + mode +
                                 (std::string(mode) == "isosurface" ? " --iso 300" : "");
        const auto spare = dir / (std::string(mode) + "_spare");
        const auto shortOf = dir / (std::string(mode) + "_short");
        RunResult a = runLucent(args + " -o " + quote(spare.string()));
        ASSERT_EQ(a.exitCode, 0) << a.err;
        RunResult b = runWithAvailable("0.6", args + " -o " + quote(shortOf.string()));
        ASSERT_EQ(b.exitCode, 0) << b.err;
        for (const char* frame : {"frame_000.png", "frame_001.png", "frame_002.png"}) {
            const std::string x = slurp(spare / frame), y = slurp(shortOf / frame);
            EXPECT_FALSE(x.empty()) << mode << " " << frame;
            EXPECT_TRUE(x == y) << mode << " " << frame;
        }
    }
    // bench render takes the same path, and runs.
    RunResult bench = runWithAvailable(
        "0.6", "bench render " + quote(nii.string()) + " --size 64x64 --frames 2 --json");
    ASSERT_EQ(bench.exitCode, 0) << bench.err;
    const auto j = nlohmann::json::parse(bench.out);
    EXPECT_GT(j["samples_per_frame"].get<double>(), 0);
}

}  // namespace
}  // namespace lucent::cli_test
