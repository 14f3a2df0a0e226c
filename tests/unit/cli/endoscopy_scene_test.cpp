// `lucent render --endoscopy --fly ... --save-scene`: the scene records the fly-through (the
// path itself, frames, look-ahead, up), `render --scene` flies it again frame for frame, flags
// override it, older scenes without the key load as before, and bad values are refused.
#include <gtest/gtest.h>
#include <lucent/io/nifti.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace lucent {
namespace {

using cli_test::quote;
using cli_test::runLucent;
using cli_test::slurp;

// Tissue at 40 HU, 1 mm voxels, x, y in -11.5..11.5, z in 0..47, with an air tube (-1000 HU,
// radius 5 mm) along z at x = y = 0.
void writeTube(const std::filesystem::path& path) {
    VolumeGeometry g;
    g.dims = {24, 24, 48};
    g.originMm = {-11.5, -11.5, 0};
    Volume v = Volume::create(g, VoxelType::Int16).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k)
        for (std::int64_t j = 0; j < g.dims.y; ++j)
            for (std::int64_t i = 0; i < g.dims.x; ++i) {
                const Vec3d p = w.apply({double(i), double(j), double(k)});
                v.setValue(i, j, k, std::hypot(p.x, p.y) < 5 ? -1000 : 40);
            }
    ASSERT_TRUE(io::writeNifti(v, path));
}

int countFiles(const std::filesystem::path& folder) {
    int n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(folder)) ++n;
    return n;
}

struct EndoscopySceneTest : ::testing::Test {
    void SetUp() override {
        writeTube(tube);
        std::ofstream(path) << R"({"points": [[0, 0, 4], [0.5, 0, 20], [0, 0, 40]]})";
        // 3 frames at 32x32, a look-ahead and an up that are not the defaults.
        const auto r = runLucent("render " + quote(tube) + " --endoscopy --fly " + quote(path) +
                                 " --frames 3 --look-ahead 7 --up 1,0,0 --size 32x32 -o " +
                                 quote(frames) + " --save-scene " + quote(scene));
        ASSERT_EQ(r.exitCode, 0) << r.err;
        std::filesystem::remove(path);  // the scene holds the path itself
    }
    nlohmann::json sceneJson() const { return nlohmann::json::parse(slurp(scene)); }
    void writeScene(const std::filesystem::path& to, const nlohmann::json& j) const {
        std::ofstream(to) << j.dump(2);
    }
    test::TempDir dir;
    std::filesystem::path tube = dir / "tube.nii", path = dir / "path.json",
                          frames = dir / "frames", scene = dir / "scene.json";
};

TEST_F(EndoscopySceneTest, TheSceneRecordsTheFlyThroughAndRendersTheSameFrames) {
    const auto fly = sceneJson()["endoscopy"]["fly"];
    EXPECT_EQ(fly["points"].size(), 3u);
    EXPECT_EQ(fly["frames"], 3);
    EXPECT_EQ(fly["lookAheadMm"], 7.0);
    EXPECT_EQ(fly["up"], nlohmann::json::array({1.0, 0.0, 0.0}));
    const auto again = dir / "again";
    const auto r = runLucent("render --scene " + quote(scene) + " -o " + quote(again));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    ASSERT_EQ(countFiles(again), 3);
    for (const char* name : {"frame_000.png", "frame_001.png", "frame_002.png"})
        EXPECT_EQ(slurp(again / name), slurp(frames / name)) << name;
    EXPECT_NE(slurp(frames / "frame_000.png"), slurp(frames / "frame_002.png"));
    // Saved again from the scene, it records the same fly-through.
    const auto resaved = dir / "resaved.json";
    ASSERT_EQ(runLucent("render --scene " + quote(scene) + " -o " + quote(dir / "again2") +
                        " --save-scene " + quote(resaved))
                  .exitCode,
              0);
    EXPECT_EQ(nlohmann::json::parse(slurp(resaved))["endoscopy"], sceneJson()["endoscopy"]);
}

TEST_F(EndoscopySceneTest, FlagsOverrideTheScenesFlyThrough) {
    // --frames and --look-ahead over the scene's: as the command with those values.
    std::ofstream(path) << R"({"points": [[0, 0, 4], [0.5, 0, 20], [0, 0, 40]]})";
    const auto direct = dir / "direct";
    ASSERT_EQ(runLucent("render " + quote(tube) + " --endoscopy --fly " + quote(path) +
                        " --frames 2 --look-ahead 4 --up 1,0,0 --size 32x32 -o " + quote(direct))
                  .exitCode,
              0);
    const auto over = dir / "over";
    const auto r = runLucent("render --scene " + quote(scene) + " --frames 2 --look-ahead 4 -o " +
                             quote(over));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    ASSERT_EQ(countFiles(over), 2);
    for (const char* name : {"frame_000.png", "frame_001.png"})
        EXPECT_EQ(slurp(over / name), slurp(direct / name)) << name;
    // A camera of its own replaces the fly-through: one PNG.
    const auto left = dir / "left.png";
    const auto v = runLucent("render --scene " + quote(scene) + " --view left -o " + quote(left));
    ASSERT_EQ(v.exitCode, 0) << v.err;
    EXPECT_TRUE(std::filesystem::is_regular_file(left));
}

TEST_F(EndoscopySceneTest, AnOlderSceneWithoutTheKeyRendersItsOneCamera) {
    auto j = sceneJson();
    j.erase("endoscopy");
    const auto old = dir / "old.json";
    writeScene(old, j);
    const auto out = dir / "old.png";
    const auto r = runLucent("render --scene " + quote(old) + " -o " + quote(out));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(std::filesystem::is_regular_file(out));
    EXPECT_EQ(slurp(out), slurp(frames / "frame_000.png"));  // the first frame's camera
}

TEST_F(EndoscopySceneTest, BadValuesAreRefusedWithOneLineNamingTheKey) {
    const std::string text = slurp(scene);
    auto edited = [&](const std::string& what, const std::string& to) {
        std::string t = text;
        const auto at = t.find(what);
        EXPECT_NE(at, std::string::npos) << what;
        return at == std::string::npos ? t : t.replace(at, what.size(), to);
    };
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"\"frames\": 3", "\"frames\": 0"},
        {"\"frames\": 3", "\"frames\": 3601"},
        {"\"frames\": 3", "\"frames\": 2.5"},
        {"\"frames\": 3", "\"frames\": \"3\""},
        {"\"lookAheadMm\": 7.0", "\"lookAheadMm\": 0"},
        {"\"up\": [", "\"up\": [0, 0, 0], \"x\": ["},
    };
    std::vector<std::string> texts;
    for (const auto& [what, to] : cases) texts.push_back(edited(what, to));
    auto j = sceneJson();
    j["endoscopy"]["fly"]["points"] = nlohmann::json::array({{0, 0, 4}});
    texts.push_back(j.dump());
    j["endoscopy"]["fly"]["points"] = nlohmann::json::array({{0, 0, 4}, {0, 0, 4}});
    texts.push_back(j.dump());
    j["endoscopy"]["fly"]["points"] = nlohmann::json::array({{0, 0, 4}, {0, 0}});
    texts.push_back(j.dump());
    j["endoscopy"]["fly"].erase("points");
    texts.push_back(j.dump());
    j["endoscopy"] = 3;
    texts.push_back(j.dump());
    const auto bad = dir / "bad.json";
    auto refused = [&](const std::string& t, const std::string& message) {
        std::ofstream(bad) << t;
        const auto r = runLucent("render --scene " + quote(bad) + " -o " + quote(dir / "out"));
        EXPECT_EQ(r.exitCode, 2) << t << "\n" << r.err;
        EXPECT_NE(r.err.find(message), std::string::npos) << t << "\n" << r.err;
        EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
        EXPECT_EQ(cli_test::lineCount(r.err), 1) << r.err;
    };
    for (const auto& t : texts) refused(t, "\"endoscopy\"");
    // NaN and overflowing numbers are not JSON: refused by the parser, naming the file.
    j["endoscopy"] = {{"fly", {{"points", "P"}, {"frames", 3}}}};
    for (const char* points : {"[[0, 0, 4], [0, 1e999, 20]]", "[[0, 0, 4], [0, NaN, 20]]"}) {
        std::string t = j.dump();
        refused(t.replace(t.find("\"P\""), 3, points), "not valid JSON");
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
}  // namespace lucent
