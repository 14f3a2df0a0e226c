// `render --denoise` as a scene records it: --save-scene writes the method and strength, and
// --scene renders the same bytes; a bad method or strength in a scene is one line, exit 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/test_support.h"
#include "unit/cli/cli_run.h"

namespace lucent::cli_test {
namespace {

namespace fs = std::filesystem;

TEST(DenoiseScene, ASavedSceneDenoisesAgain) {
    test::TempDir dir;
    const std::string in = quote((dir / "head.nrrd").string());
    ASSERT_EQ(runLucent("phantom " + in + " --dims 24,24,24").exitCode, 0);
    const auto first = runLucent(
        "render " + in + " --denoise median --strength 2 --size 48x48 -o " +
        quote((dir / "a.png").string()) + " --save-scene " + quote((dir / "s.json").string()));
    ASSERT_EQ(first.exitCode, 0) << first.err;
    const std::string scene = slurp(dir / "s.json");
    EXPECT_NE(scene.find("\"denoise\""), std::string::npos) << scene;
    EXPECT_NE(scene.find("\"median\""), std::string::npos) << scene;
    const auto again = runLucent("render --scene " + quote((dir / "s.json").string()) + " -o " +
                                 quote((dir / "b.png").string()));
    ASSERT_EQ(again.exitCode, 0) << again.err;
    EXPECT_EQ(slurp(dir / "a.png"), slurp(dir / "b.png"));
    // The plain render differs: the filter really ran.
    ASSERT_EQ(
        runLucent("render " + in + " --size 48x48 -o " + quote((dir / "c.png").string())).exitCode,
        0);
    EXPECT_NE(slurp(dir / "a.png"), slurp(dir / "c.png"));
}

TEST(DenoiseScene, ABadMethodOrStrengthInASceneIsRefused) {
    test::TempDir dir;
    const std::string in = quote((dir / "head.nrrd").string());
    ASSERT_EQ(runLucent("phantom " + in + " --dims 16,16,16").exitCode, 0);
    ASSERT_EQ(runLucent("render " + in + " --size 16x16 -o " + quote((dir / "a.png").string()) +
                        " --save-scene " + quote((dir / "good.json").string()))
                  .exitCode,
              0);
    const std::string good = slurp(dir / "good.json");
    ASSERT_EQ(good.front(), '{');
    for (const std::string denoise :
         {R"({"method": "gaussian"})", R"({"method": "median", "strength": 0})",
          R"({"strength": 1})"}) {
        std::ofstream(dir / "s.json") << "{\"denoise\": " << denoise << ", " << good.substr(1);
        const auto r = runLucent("render --scene " + quote((dir / "s.json").string()) + " -o " +
                                 quote((dir / "x.png").string()));
        EXPECT_EQ(r.exitCode, 2) << denoise << "\n" << r.err;
        EXPECT_NE(r.err.find("denoise"), std::string::npos) << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_FALSE(fs::exists(dir / "x.png"));
    }
}

}  // namespace
}  // namespace lucent::cli_test
