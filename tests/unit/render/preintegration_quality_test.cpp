// Issue 16's quality gate on the real CT of ../shared/data: the default render (no sample
// distance) with the CT presets and two transfer functions written for the test (thin
// semi-transparent soft tissue; a narrow opaque band, which pre-integrated classification
// renders) is >= 40 dB from the reference, >= 40 dB from half the default step, and the same
// for 1 and N threads.
#include <gtest/gtest.h>
#include <lucent/io/open.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>

#include <cstdio>
#include <string>

#include "render_test_util.h"
#include "support/test_support.h"

namespace lucent::render {
namespace {

using testutil::psnr;

struct GateCase {
    const char* name;
    std::string preset, tfPath;
};

TEST(PreIntegrationQuality, DefaultStepKeepsTheGate) {
    LUCENT_REQUIRE_DATA(dir, "ct_head_phantom_philips_1mm_dicom");
    auto opened = io::open(dir);
    ASSERT_TRUE(opened) << opened.error().message;
    const auto ct = std::make_shared<const Volume>(std::move(opened).value());
    const auto tf = test::sourceDir() / "bench/tf";
    const GateCase cases[] = {{"ct-bone", "ct-bone", ""},
                              {"ct-skin-bone", "ct-skin-bone", ""},
                              {"thin soft tissue", "", (tf / "ct-soft-tissue-thin.json").string()},
                              {"narrow band", "", (tf / "ct-narrow-band.json").string()}};
    for (const auto& c : cases) {
        RenderOptions o;
        o.preset = c.preset;
        o.tfPath = c.tfPath;
        o.width = o.height = 160;
        o.azimuthDeg = 30;
        auto setupR = buildScene(ct, o);
        ASSERT_TRUE(setupR) << c.name << ": " << setupR.error().message;
        auto setup = std::move(setupR).value();
        setup.params.threads = 4;
        const auto normal = renderImage(setup.scene, setup.params).value();
        auto one = setup;
        one.params.threads = 1;
        const auto single = renderImage(one.scene, one.params).value();
        auto half = setup;
        half.scene.quality.sampleDistanceMm =
            0.5 * effectiveSampleDistanceMm(setup.scene, setup.params);
        const auto fine = renderImage(half.scene, half.params).value();
        auto ref = setup;
        ref.params.reference = true;
        const auto reference = renderImage(ref.scene, ref.params).value();
        const double dbRef = psnr(normal.image, reference.image),
                     dbHalf = psnr(normal.image, fine.image);
        std::printf("%s: default vs reference %.1f dB, default vs half step %.1f dB\n", c.name,
                    dbRef, dbHalf);
        EXPECT_GE(dbRef, 40.0) << c.name;
        EXPECT_GE(dbHalf, 40.0) << c.name;
        EXPECT_EQ(normal.image.rgba, single.image.rgba) << c.name << ": 1 vs 4 threads";
    }
}

}  // namespace
}  // namespace lucent::render
