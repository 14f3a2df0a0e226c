// A scene's reader options as `lucent render --scene` meets them: a value the library cannot
// parse is one line naming the scene file, never an escaping exception (exit 4).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.h"

namespace lucent {
namespace {

using namespace cli_test;

TEST(CliSceneReaderOptions, UnparsableRawHeaderBytesIsOneLineNamingTheScene) {
    test::TempDir dir;
    const auto nii = dir / "head.nii";
    ASSERT_EQ(runLucent("phantom " + quote(nii.string()) + " --dims 16,16,16").exitCode, 0);
    const auto scene = dir / "scene.json";
    ASSERT_EQ(runLucent("render " + quote(nii.string()) + " --size 16x16 -o " +
                        quote((dir / "a.png").string()) + " --save-scene " + quote(scene.string()))
                  .exitCode,
              0);
    auto json = nlohmann::json::parse(slurp(scene));
    json["input"]["options"]["rawHeaderBytes"] = "twelve";
    std::ofstream(scene, std::ios::trunc) << json.dump(2);

    const RunResult r = runLucent("render --scene " + quote(scene.string()) + " -o " +
                                  quote((dir / "b.png").string()));
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(scene.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("rawHeaderBytes"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lucent
