// `render --gradient-smoothing MM`: a bad value is one line naming the flag, exit 1, no file;
// --save-scene records the sigma in the appearance and --scene renders the same bytes again;
// a scene file from before the option still loads (no smoothing), and `bench render` takes it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/test_support.h"
#include "unit/cli/cli_run.h"

namespace lucent::cli_test {
namespace {

namespace fs = std::filesystem;

TEST(GradientSmoothing, BadValuesNameTheFlag) {
    test::TempDir dir;
    const std::string in = quote((dir / "head.nrrd").string());
    ASSERT_EQ(runLucent("phantom " + in + " --dims 16,16,16").exitCode, 0);
    for (const std::string bad : {"-1", "nan", "inf", "1e9", "21", "abc"}) {
        const auto r = runLucent("render " + in + " --size 16x16 --gradient-smoothing " + bad +
                                 " -o " + quote((dir / "x.png").string()));
        EXPECT_EQ(r.exitCode, 1) << bad << "\n" << r.err;
        EXPECT_NE(r.err.find("--gradient-smoothing"), std::string::npos) << bad << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_FALSE(fs::exists(dir / "x.png"));
    }
}

TEST(GradientSmoothing, ASavedSceneSmoothesAgain) {
    test::TempDir dir;
    const std::string in = quote((dir / "head.nrrd").string());
    ASSERT_EQ(runLucent("phantom " + in + " --dims 24,24,24").exitCode, 0);
    const auto first = runLucent("render " + in + " --gradient-smoothing 1.5 --size 48x48 -o " +
                                 quote((dir / "a.png").string()) + " --save-scene " +
                                 quote((dir / "s.json").string()));
    ASSERT_EQ(first.exitCode, 0) << first.err;
    const std::string scene = slurp(dir / "s.json");
    EXPECT_NE(scene.find("\"gradientSmoothingMm\": 1.5"), std::string::npos) << scene;
    const auto again = runLucent("render --scene " + quote((dir / "s.json").string()) + " -o " +
                                 quote((dir / "b.png").string()));
    ASSERT_EQ(again.exitCode, 0) << again.err;
    EXPECT_EQ(slurp(dir / "a.png"), slurp(dir / "b.png"));
    // 0 is the plain render, byte for byte; smoothing changed the picture.
    ASSERT_EQ(
        runLucent("render " + in + " --size 48x48 -o " + quote((dir / "c.png").string())).exitCode,
        0);
    ASSERT_EQ(runLucent("render " + in + " --gradient-smoothing 0 --size 48x48 -o " +
                        quote((dir / "d.png").string()))
                  .exitCode,
              0);
    EXPECT_EQ(slurp(dir / "c.png"), slurp(dir / "d.png"));
    EXPECT_NE(slurp(dir / "a.png"), slurp(dir / "c.png"));
    // The flag overrides the scene's sigma.
    ASSERT_EQ(runLucent("render --scene " + quote((dir / "s.json").string()) +
                        " --gradient-smoothing 0 -o " + quote((dir / "e.png").string()))
                  .exitCode,
              0);
    EXPECT_EQ(slurp(dir / "c.png"), slurp(dir / "e.png"));
    // A bad sigma inside a scene's appearance: one line naming it, exit 2.
    std::string broken = scene;
    broken.replace(broken.find("\"gradientSmoothingMm\": 1.5"), 26, "\"gradientSmoothingMm\": -3");
    std::ofstream(dir / "bad.json") << broken;
    const auto r = runLucent("render --scene " + quote((dir / "bad.json").string()) + " -o " +
                             quote((dir / "x.png").string()));
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("gradientSmoothingMm"), std::string::npos) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(GradientSmoothing, BenchRenderTakesIt) {
    test::TempDir dir;
    const std::string in = quote((dir / "head.nrrd").string());
    ASSERT_EQ(runLucent("phantom " + in + " --dims 16,16,16").exitCode, 0);
    const auto ok =
        runLucent("bench render " + in + " --size 16x16 --frames 1 --gradient-smoothing 1");
    EXPECT_EQ(ok.exitCode, 0) << ok.err;
    const auto bad = runLucent("bench render " + in + " --size 16x16 --gradient-smoothing -2");
    EXPECT_EQ(bad.exitCode, 1) << bad.err;
    EXPECT_NE(bad.err.find("--gradient-smoothing"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace lucent::cli_test
