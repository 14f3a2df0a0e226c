// Scene files record the viewer's measurements (kind, view, points): they survive the round
// trip, scenes without them load with none, and bad values are refused naming the key.
#include <gtest/gtest.h>
#include <lucent/render/renderer.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/phantom.h>

#include <memory>
#include <string>

namespace lucent::scene {
namespace {

render::SceneSetup smallSetup() {
    HeadPhantomOptions o;
    o.dims = {32, 38, 32};
    o.spacingMm = {6.0, 6.0, 6.0};
    auto volume = std::make_shared<const Volume>(makeHeadPhantom(o).value());
    render::RenderOptions options;
    options.width = 32;
    options.height = 32;
    return render::buildScene(volume, options).value();
}

TEST(SceneMeasurements, SurviveTheRoundTrip) {
    SceneFile file;
    file.measurements = {
        Measurement{"ruler", "axial", {{1, 2, 3}, {4.5, -6, 3}}},
        Measurement{"angle", "coronal", {{0, 0, 0}, {10, 0, 0}, {10, 0, 10}}},
        Measurement{"rectangle", "sagittal", {{0, -5, 5}, {0, 5, -5}}},
        Measurement{"ellipse", "axial", {{-1, -1, 0.25}, {1, 1, 0.25}}},
    };
    const auto back = sceneFromJson(sceneToJson(file, smallSetup()));
    ASSERT_TRUE(back) << back.error().describe();
    EXPECT_EQ(back->measurements, file.measurements);
}

TEST(SceneMeasurements, OldScenesLoadWithoutThem) {
    const auto back = sceneFromJson(sceneToJson(SceneFile{}, smallSetup()));
    ASSERT_TRUE(back);
    EXPECT_TRUE(back->measurements.empty());
    EXPECT_EQ(sceneToJson(SceneFile{}, smallSetup()).find("measurements"), std::string::npos);
}

TEST(SceneMeasurements, BadValuesAreRefusedNamingTheKey) {
    const auto refuse = [](const std::string& measurements, const std::string& expected) {
        const std::string json = R"({"lucentScene": 1, "measurements": )" + measurements + "}";
        const auto r = sceneFromJson(json, "s.json");
        ASSERT_FALSE(r) << measurements;
        EXPECT_EQ(r.error().code, ErrorCode::InvalidFormat);
        EXPECT_NE(r.error().message.find(expected), std::string::npos) << r.error().message;
    };
    refuse(R"({})", "\"measurements\" must be a list");
    refuse(R"([3])", "each measurement must be an object");
    refuse(R"([{"kind": "circle", "view": "axial", "points": []}])", "unknown measurement");
    refuse(R"([{"kind": "ruler", "view": "oblique", "points": [[0,0,0],[1,1,1]]}])",
           "\"view\" must be axial");
    refuse(R"([{"kind": "angle", "view": "axial", "points": [[0,0,0],[1,1,1]]}])",
           "list of 3 [x, y, z]");
    refuse(R"([{"kind": "ruler", "view": "axial", "points": [[0,0,0],[1,"a",1]]}])",
           "list of [x, y, z]");
}

}  // namespace
}  // namespace lucent::scene
