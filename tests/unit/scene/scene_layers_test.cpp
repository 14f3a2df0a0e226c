// Scene files record the slice layers: a segmentation (path, colour table, opacity, outline,
// hidden labels) and an overlay (path, colour map, range, opacity) survive the round trip;
// scenes without them load as before; wrong values are refused naming their key.
#include <gtest/gtest.h>
#include <lucent/render/renderer.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/phantom.h>

#include <memory>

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

TEST(SceneLayers, SurviveTheRoundTrip) {
    SceneFile file;
    file.inputPath = "/data/head.nii.gz";
    file.segmentations = {
        SegmentationLayer{"/data/aal.nii.gz", "/data/aal.json", 0.25f, true, {3, 7}}};
    file.overlay = OverlayLayer{"/data/pet.nii.gz", "two-sided", std::pair{1.5, 9.0}, 0.75f};
    const std::string json = sceneToJson(file, smallSetup());
    const auto back = sceneFromJson(json);
    ASSERT_TRUE(back) << back.error().describe();
    ASSERT_EQ(back->segmentations.size(), 1u);
    EXPECT_EQ(back->segmentations[0], file.segmentations[0]);
    ASSERT_TRUE(back->overlay);
    EXPECT_EQ(*back->overlay, *file.overlay);

    // Defaults stay defaults: no colour table, no range, no colour map.
    file.segmentations = {SegmentationLayer{}};
    file.segmentations[0].path = "/data/seg.nrrd";
    file.overlay = OverlayLayer{};
    file.overlay->path = "/data/pet.nii.gz";
    const auto plain = sceneFromJson(sceneToJson(file, smallSetup())).value();
    EXPECT_EQ(plain.segmentations[0], file.segmentations[0]);
    EXPECT_EQ(*plain.overlay, *file.overlay);
    EXPECT_FALSE(plain.overlay->range);
}

TEST(SceneLayers, OldScenesLoadWithoutLayers) {
    const auto old = sceneFromJson(R"({"lucentScene": 1, "input": {"path": "/data/head"}})");
    ASSERT_TRUE(old) << old.error().describe();
    EXPECT_TRUE(old->segmentations.empty());
    EXPECT_FALSE(old->overlay);
}

TEST(SceneLayers, RelativePathsAreBesideTheScene) {
    const auto s = sceneFromJson(
        R"({"lucentScene": 1, "segmentation": {"path": "seg.nii", "colors": "c.json"},
            "overlay": {"path": "pet.nii"}})",
        "/studies/a/scene.json");
    ASSERT_TRUE(s) << s.error().describe();
    EXPECT_EQ(s->segmentations[0].path, "/studies/a/seg.nii");
    EXPECT_EQ(s->segmentations[0].colors, "/studies/a/c.json");
    EXPECT_EQ(s->overlay->path, "/studies/a/pet.nii");
}

TEST(SceneLayers, WrongValuesAreRefused) {
    for (const char* text : {
             R"({"lucentScene": 1, "segmentation": "seg.nii"})",
             R"({"lucentScene": 1, "segmentation": {"path": "s", "opacity": 2}})",
             R"({"lucentScene": 1, "segmentation": {"path": "s", "hidden": [0]}})",
             R"({"lucentScene": 1, "segmentation": {"path": "s", "outline": 1}})",
             R"({"lucentScene": 1, "overlay": {"path": "p", "colormap": "rainbow"}})",
             R"({"lucentScene": 1, "overlay": {"path": "p", "range": [1]}})",
             R"({"lucentScene": 1, "overlay": {}})",
             R"({"lucentScene": 1, "segmentations": {"path": "s"}})",
             R"({"lucentScene": 1, "segmentations": [{"path": "s"}, "t"]})",
         }) {
        const auto s = sceneFromJson(text, "scene.json");
        ASSERT_FALSE(s) << text;
        EXPECT_EQ(s.error().code, ErrorCode::InvalidFormat) << text;
    }
}

TEST(SceneLayers, SeveralSegmentationsKeepTheirOrder) {
    SceneFile file;
    file.inputPath = "/data/head.nii.gz";
    file.segmentations = {SegmentationLayer{"/data/organ.nii", "", 0.5f, false, {}},
                          SegmentationLayer{"/data/tumour.nii", "/data/t.json", 1.0f, true, {2}}};
    const auto back = sceneFromJson(sceneToJson(file, smallSetup()));
    ASSERT_TRUE(back) << back.error().describe();
    EXPECT_EQ(back->segmentations, file.segmentations);

    // An older scene's single "segmentation" comes first, before a newer list.
    const auto mixed = sceneFromJson(
        R"({"lucentScene": 1, "segmentation": {"path": "/a.nii"},
            "segmentations": [{"path": "/b.nii"}, {"path": "/c.nii"}]})");
    ASSERT_TRUE(mixed) << mixed.error().describe();
    ASSERT_EQ(mixed->segmentations.size(), 3u);
    EXPECT_EQ(mixed->segmentations[0].path, "/a.nii");
    EXPECT_EQ(mixed->segmentations[2].path, "/c.nii");

    // A bound on the count, before any label map is read.
    std::string many = R"({"lucentScene": 1, "segmentations": [)";
    for (std::size_t n = 0; n <= kMaxSegmentations; ++n)
        many += std::string(n ? "," : "") + R"({"path": "/s.nii"})";
    const auto tooMany = sceneFromJson(many + "]}");
    ASSERT_FALSE(tooMany);
    EXPECT_NE(tooMany.error().describe().find("at most 32"), std::string::npos);
}

}  // namespace
}  // namespace lucent::scene
