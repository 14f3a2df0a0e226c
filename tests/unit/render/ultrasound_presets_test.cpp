// The ultrasound presets on a reconstructed-like volume (uint8, 0 where no frame reached, a
// speckled ball of echoes inside): the never-scanned voxels are transparent, not black (rays
// that meet only them leave the background untouched), the echoes opaque surfaces, and the
// presets take their gradient through the smoothing they set.
#include <gtest/gtest.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/transfer/presets.h>

#include <cmath>
#include <cstdint>
#include <random>

namespace lucent::render {
namespace {

std::shared_ptr<const Volume> scannedBall() {
    VolumeGeometry g;
    g.dims = {40, 40, 40};
    g.spacingMm = {0.5, 0.5, 0.5};
    auto v = Volume::create(g, VoxelType::UInt8).value();
    v.info().modality = "US";
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> echo(120, 250);
    for (std::int64_t k = 0; k < 40; ++k) {
        for (std::int64_t j = 0; j < 40; ++j) {
            for (std::int64_t i = 0; i < 40; ++i) {
                const double r = length(toDouble(Vec3i{i, j, k}) - Vec3d{19.5, 19.5, 19.5});
                v.setValue(i, j, k, r < 12 ? echo(rng) : 0);
            }
        }
    }
    return std::make_shared<const Volume>(std::move(v));
}

TEST(UltrasoundPresets, NeverScannedVoxelsAreTransparentAndEchoesOpaque) {
    const auto v = scannedBall();
    for (const char* preset : {"us-fetal", "us-soft-tissue"}) {
        EXPECT_GT(transfer::loadPreset(preset).value().gradientSmoothingMm, 0) << preset;
        RenderOptions o;
        o.preset = preset;
        o.width = o.height = 64;
        o.transparent = true;
        o.background = {1, 1, 1};
        auto setup = buildScene(v, o).value();
        const auto r = renderImage(setup.scene, setup.params).value();
        // A corner ray crosses the volume's box but only zeros; the centre one meets the ball.
        EXPECT_TRUE(std::isfinite(r.values[2 * 64 + 2])) << preset;
        EXPECT_EQ(r.image.pixel(2, 2)[3], 0) << preset;
        EXPECT_GE(r.image.pixel(32, 32)[3], 250) << preset;
    }
}

}  // namespace
}  // namespace lucent::render
