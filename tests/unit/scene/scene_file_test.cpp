// Scene files: the JSON round trip reproduces the image, reader settings travel typed, older
// files (string modes, reader options as strings) still load.
#include <gtest/gtest.h>
#include <lucent/render/renderer.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/phantom.h>

#include <memory>

namespace lucent::scene {
namespace {

using render::buildScene;
using render::RenderOptions;

std::shared_ptr<const Volume> smallHead() {
    HeadPhantomOptions o;
    o.dims = {64, 76, 64};
    o.spacingMm = {3.0, 3.0, 3.0};
    return std::make_shared<const Volume>(makeHeadPhantom(o).value());
}

TEST(SceneFile, ReproducesTheImage) {
    auto volume = smallHead();
    SceneFile file;
    RenderOptions& o = file.render;
    o.preset = "ct-bone";
    o.width = 80;
    o.height = 64;
    o.azimuthDeg = 40;
    o.shiftHu = 50;
    o.noShade = true;
    o.crop = render::CropBox{{2, 0, 0}, {60, 70, 60}};
    o.background = {0.1, 0.2, 0.3};
    file.inputPath = "/data/head";
    file.readOptions.spacingMm = Vec3d{1, 1, 2};
    auto setup = buildScene(volume, o).value();
    const std::string json = sceneToJson(file, setup);
    EXPECT_NE(json.find("\"spacing\": \"1,1,2\""), std::string::npos) << json;
    auto back = sceneFromJson(json).value();
    EXPECT_EQ(back.inputPath, "/data/head");
    ASSERT_TRUE(back.readOptions.spacingMm);
    EXPECT_EQ(*back.readOptions.spacingMm, (Vec3d{1, 1, 2}));
    EXPECT_TRUE(sameRecordedReadOptions(back.readOptions, file.readOptions));
    auto again = buildScene(volume, back.render).value();
    EXPECT_EQ(again.scene.appearance, setup.scene.appearance);
    auto a = render::renderImage(setup.scene, setup.params).value();
    auto b = render::renderImage(again.scene, again.params).value();
    EXPECT_EQ(a.image.rgba, b.image.rgba);
    EXPECT_FALSE(sceneFromJson("{\"x\": 1}"));
}

TEST(SceneFile, PlanesSurviveTheRoundTrip) {
    auto volume = smallHead();
    SceneFile file;
    file.render.planes = true;
    file.render.planesPointMm = Vec3d{1, 2, 3};
    file.render.planesWindow = transfer::ValueInterval{-160, 240};
    auto setup = buildScene(volume, file.render);
    ASSERT_TRUE(setup);
    auto back = sceneFromJson(sceneToJson(file, *setup));
    ASSERT_TRUE(back) << back.error().describe();
    EXPECT_TRUE(back->render.planes);
    ASSERT_TRUE(back->render.planesPointMm);
    EXPECT_EQ(*back->render.planesPointMm, (Vec3d{1, 2, 3}));
    ASSERT_TRUE(back->render.planesWindow);
    EXPECT_EQ(back->render.planesWindow->lower, -160);
    EXPECT_FALSE(back->render.planesOnly);
}

// A file as earlier versions wrote it: mode and reader options as strings.
TEST(SceneFile, ReadsTheEarlierFormat) {
    const auto file = sceneFromJson(R"({"lucentScene": 1,
        "input": {"path": "/data/stack", "options": {"spacing": "0.7,0.7,2", "flipSlices": "true",
                  "stackOrientation": "PIL", "series": "1.2.3"}},
        "mode": "mip", "size": [64, 48], "iso": [300, -400]})");
    ASSERT_TRUE(file) << file.error().describe();
    EXPECT_EQ(file->render.mode, render::RenderMode::Mip);
    EXPECT_EQ(file->render.width, 64);
    EXPECT_EQ(file->readOptions.spacingMm->x, 0.7);
    EXPECT_TRUE(file->readOptions.flipSlices);
    EXPECT_EQ(file->readOptions.stackOrientation, "PIL");
    EXPECT_EQ(*file->readOptions.seriesUid, "1.2.3");
    // Written back in the same form (shortest numbers: 0.7, not 0.69999999999999996).
    EXPECT_EQ(io::readOptionsToMap(file->readOptions).at("spacing"), "0.7,0.7,2");
    const auto noMode = sceneFromJson(R"({"lucentScene": 1, "mode": ""})");
    ASSERT_TRUE(noMode);
    EXPECT_FALSE(noMode->render.mode);  // "": the appearance's default mode
}

TEST(SceneFile, RefusesUnknownModesAndReaderSettingsNamingTheFile) {
    const auto mode = sceneFromJson(R"({"lucentScene": 1, "mode": "xray"})", "a.json");
    ASSERT_FALSE(mode);
    EXPECT_EQ(mode.error().code, ErrorCode::InvalidFormat);
    EXPECT_NE(mode.error().message.find("xray"), std::string::npos);
    const auto reader = sceneFromJson(
        R"({"lucentScene": 1, "input": {"options": {"rawHeaderBytes": "twelve"}}})", "b.json");
    ASSERT_FALSE(reader);
    EXPECT_EQ(reader.error().code, ErrorCode::InvalidFormat);
    EXPECT_EQ(reader.error().path, "b.json");
    EXPECT_NE(reader.error().message.find("rawHeaderBytes"), std::string::npos);
}

TEST(SceneFile, RecordedReaderSettingsApplyOverOthers) {
    io::ReadOptions scene;
    scene.spacingMm = Vec3d{1, 1, 3};
    io::ReadOptions cli;
    cli.flipSlices = true;
    cli.maxBytes = 1234;
    applyRecordedReadOptions(scene, cli);
    EXPECT_EQ(cli.spacingMm->z, 3);
    EXPECT_TRUE(cli.flipSlices);  // not recorded in the scene: kept
    EXPECT_EQ(cli.maxBytes, 1234u);
}

}  // namespace
}  // namespace lucent::scene
