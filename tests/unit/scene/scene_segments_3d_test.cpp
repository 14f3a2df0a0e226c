// Scene files record how a segmentation is drawn in 3D: the surfaces' opacity and the anatomy's
// weight under them survive the round trip, default to 1 and 0.5, and are refused out of 0..1.
#include <gtest/gtest.h>
#include <lucent/render/renderer.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/phantom.h>

#include <memory>

namespace lucent::scene {
namespace {

render::SceneSetup tinySetup() {
    HeadPhantomOptions o;
    o.dims = {16, 16, 16};
    o.spacingMm = {12.0, 12.0, 12.0};
    auto volume = std::make_shared<const Volume>(makeHeadPhantom(o).value());
    render::RenderOptions options;
    options.width = options.height = 16;
    return render::buildScene(volume, options).value();
}

TEST(SceneSegments3d, OpacitiesSurviveTheRoundTrip) {
    SceneFile file;
    file.inputPath = "/data/head.nii.gz";
    file.segmentations = {SegmentationLayer{}};
    file.segmentations[0].path = "/data/aal.nii.gz";
    file.segmentations[0].surfaceOpacity = 0.75f;
    file.segmentations[0].anatomyOpacity = 0.25f;
    const auto back = sceneFromJson(sceneToJson(file, tinySetup()));
    ASSERT_TRUE(back) << back.error().describe();
    ASSERT_EQ(back->segmentations.size(), 1u);
    EXPECT_EQ(back->segmentations[0], file.segmentations[0]);
}

TEST(SceneSegments3d, DefaultsAndRangeChecks) {
    const auto plain =
        sceneFromJson(R"({"lucentScene": 1, "segmentation": {"path": "/data/seg.nii"}})");
    ASSERT_TRUE(plain) << plain.error().describe();
    EXPECT_EQ(plain->segmentations[0].surfaceOpacity, 1.0f);
    EXPECT_EQ(plain->segmentations[0].anatomyOpacity, 0.5f);
    for (const char* bad : {R"("anatomyOpacity": 1.5)", R"("anatomyOpacity": -0.1)",
                            R"("surfaceOpacity": 2)", R"("surfaceOpacity": "x")"}) {
        const auto r = sceneFromJson(
            std::string(R"({"lucentScene": 1, "segmentation": {"path": "/data/seg.nii", )") + bad +
            "}}");
        ASSERT_FALSE(r) << bad;
        EXPECT_EQ(r.error().code, ErrorCode::InvalidFormat) << bad;
    }
}

}  // namespace
}  // namespace lucent::scene
