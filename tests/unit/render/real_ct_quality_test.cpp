// Quality of the fast renderer on the real CT of ../shared/data (issue 3's gates): the default
// render against the reference renderer (double precision, 1/8 step, no jitter), and the
// default sample distance against half of it (opacity correction).
#include <gtest/gtest.h>
#include <lucent/io/open.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>

#include <cstdio>

#include "render_test_util.h"
#include "support/test_support.h"

namespace lucent::render {
namespace {

using testutil::psnr;

std::shared_ptr<const Volume> loadCt(const std::filesystem::path& path) {
    auto volume = io::open(path);
    EXPECT_TRUE(volume) << (volume ? "" : volume.error().message);
    return volume ? std::make_shared<const Volume>(std::move(volume).value()) : nullptr;
}

SceneSetup ctSetup(const std::shared_ptr<const Volume>& ct,
                   const std::string& preset,
                   double azimuth) {
    RenderOptions o;
    o.preset = preset;
    o.width = o.height = 160;
    o.azimuthDeg = azimuth;
    return buildScene(ct, o).value();
}

TEST(RealCtQuality, DefaultAgainstReferenceAndHalfStep) {
    LUCENT_REQUIRE_DATA(dir, "ct_head_phantom_philips_1mm_dicom");
    const auto ct = loadCt(dir);
    ASSERT_TRUE(ct);
    for (const char* preset : {"ct-bone", "ct-skin-bone"}) {
        auto setup = ctSetup(ct, preset, 30);
        const auto normal = renderImage(setup.scene, setup.params).value();
        auto half = setup;
        half.scene.quality.sampleDistanceMm =
            0.5 * effectiveSampleDistanceMm(setup.scene, setup.params);
        const auto fine = renderImage(half.scene, half.params).value();
        setup.params.reference = true;
        const auto reference = renderImage(setup.scene, setup.params).value();
        const double dbRef = psnr(normal.image, reference.image),
                     dbHalf = psnr(normal.image, fine.image);
        std::printf(
            "%s on the real CT: default vs reference %.1f dB, default vs half step %.1f dB\n",
            preset, dbRef, dbHalf);
        EXPECT_GE(dbRef, 38.0) << preset;
        EXPECT_GE(dbHalf, 40.0) << preset;
    }
}

}  // namespace
}  // namespace lucent::render
