// Memory-aware defaults (issue 20, item 4): `lucent info` says what a render will hold, and a
// volume larger than the memory available is refused in one line that names the file and
// suggests `lucent convert ... .ome.zarr`, before anything is allocated.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace lucent::cli_test {
namespace {

TEST(MemoryCli, InfoReportsWhatARenderNeeds) {
    test::TempDir dir;
    const auto nii = dir / "head.nii";
    ASSERT_EQ(runLucent("phantom " + quote(nii.string()) + " --dims 64,64,48").exitCode, 0);
    RunResult r = runLucent("info --json " + quote(nii.string()));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto m = nlohmann::json::parse(r.out)["render_memory"];
    const double mib = 1024.0 * 1024.0;
    EXPECT_NEAR(m["volume_mib"].get<double>(), 64 * 64 * 48 * 2 / mib, 1e-9);
    EXPECT_TRUE(m["bricked"].get<bool>());
    // 4 x 4 x 3 bricks of 19^3 voxels.
    EXPECT_NEAR(m["bricked_copy_mib"].get<double>(), 48 * 6859 * 2 / mib, 1e-9);
    EXPECT_NEAR(m["smoothed_gradient_mib"].get<double>(), 64 * 64 * 48 * 4 / mib, 1e-9);
    EXPECT_NEAR(m["total_mib"].get<double>(),
                m["volume_mib"].get<double>() + m["bricked_copy_mib"].get<double>() +
                    m["min_max_grid_mib"].get<double>(),
                1e-9);
    RunResult text = runLucent("info " + quote(nii.string()));
    EXPECT_NE(text.out.find("render       "), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("bricked copy"), std::string::npos) << text.out;
}

TEST(MemoryCli, TooLittleMemoryForTheBrickedCopyIsSaid) {
    test::TempDir dir;
    const auto nii = dir / "head.nii";
    ASSERT_EQ(runLucent("phantom " + quote(nii.string()) + " --dims 64,64,48").exitCode, 0);
    // 0.5 MiB holds the volume (384 KiB) but not the copy with room to spare.
    ::setenv("LUCENT_AVAILABLE_MEMORY_MB", "0.5", 1);
    RunResult j = runLucent("info --json " + quote(nii.string()));
    ::unsetenv("LUCENT_AVAILABLE_MEMORY_MB");
    ASSERT_EQ(j.exitCode, 0) << j.err;
    const auto m = nlohmann::json::parse(j.out)["render_memory"];
    EXPECT_FALSE(m["bricked"].get<bool>());
    EXPECT_EQ(m["bricked_copy_mib"].get<double>(), 0);
    EXPECT_EQ(m["no_bricked_copy"], "not enough memory available for it");
}

TEST(MemoryCli, AVolumeLargerThanMemoryIsRefusedInOneLine) {
    test::TempDir dir;
    const auto raw = dir / "big.raw";
    std::ofstream(raw) << std::string(4096, '\0');
    // 1.9 TiB of int16 under a 1 PiB --max-memory: more than any machine running this has.
    RunResult r = runLucent("info " + quote(raw.string()) +
                            " --raw-dims 100000,100000,100 --raw-type int16 --spacing 1,1,1"
                            " --max-memory 1073741824");
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(raw.string() + ": volume of 100000x100000x100 int16"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("of memory available"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("lucent convert " + raw.string() + " out.ome.zarr"), std::string::npos)
        << r.err;
    // The same under the default --max-memory is the usual limit refusal.
    RunResult d = runLucent("info " + quote(raw.string()) +
                            " --raw-dims 100000,100000,100 --raw-type int16 --spacing 1,1,1");
    EXPECT_EQ(d.exitCode, 2) << d.err;
    EXPECT_NE(d.err.find("--max-memory"), std::string::npos) << d.err;
}

}  // namespace
}  // namespace lucent::cli_test
