// libFuzzer target for the scene-file parser, sceneFromJson, and for what `lucent render
// --scene` does with an accepted scene: buildScene on a small volume, save it again
// (sceneToJson must read back: a saved scene has to reload) and render a tiny image from it.
// The image is capped at 12x12 pixels and the sample distance at 0.05 mm or more, so that
// no input makes one run slow (tiny steps are issue 12's known "--sample-distance" hang).
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/scene/scene_file.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string_view>

namespace {

// 6x5x4 int16 voxels with anisotropic spacing and values from -1000 to about 1300.
std::shared_ptr<const lucent::Volume> smallVolume() {
    using namespace lucent;
    VolumeGeometry g;
    g.dims = {6, 5, 4};
    g.spacingMm = {1.0, 1.25, 2.0};
    g.originMm = {-3, -2, 1};
    auto v = Volume::create(g, VoxelType::Int16).value();
    int i = 0;
    for (auto& x : v.voxels<std::int16_t>()) x = static_cast<std::int16_t>(-1000 + 19 * i++);
    return std::make_shared<const Volume>(std::move(v));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace lucent::render;
    static const auto volume = smallVolume();
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    auto file = lucent::scene::sceneFromJson(text, "fuzz.scene.json");
    if (!file) {
        (void)file.error().describe();
        return 0;
    }
    auto setup = buildScene(volume, file->render);
    if (!setup) {
        (void)setup.error().describe();
        return 0;
    }
    // What --save-scene writes for an accepted scene must load and build again.
    auto reloaded =
        lucent::scene::sceneFromJson(lucent::scene::sceneToJson(*file, *setup), "round trip");
    if (!reloaded)
        std::abort();
    if (!buildScene(volume, reloaded->render))
        std::abort();

    Scene scene = setup->scene;
    RenderParams params = setup->params;
    params.width = std::min(params.width, 12);
    params.height = std::min(params.height, 12);
    params.threads = 1;
    if (scene.quality.sampleDistanceMm > 0)
        scene.quality.sampleDistanceMm = std::max(scene.quality.sampleDistanceMm, 0.05);
    params.reference = false;
    auto image = renderImage(scene, params);
    if (image &&
        image->image.rgba.size() != std::size_t(params.width) * std::size_t(params.height) * 4)
        std::abort();
    return 0;
}
