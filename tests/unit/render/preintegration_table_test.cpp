// The pre-integrated classification table (issue 16) against closed forms: a constant segment
// is point classification with opacity correction; a linear ramp across a step in the
// transfer functions composites its two parts front to back.
#include <gtest/gtest.h>
#include <lucent/transfer/appearance.h>
#include <lucent/transfer/presets.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "render/appearance_tables.h"

namespace lucent::render {
namespace {

transfer::Appearance appearance(const std::string& opacity, const std::string& color) {
    const std::string json = R"({"name": "t", "units": "value", "referenceStepMm": 1.0,
        "scalarOpacity": )" + opacity +
                             R"(, "color": )" + color + "}";
    return transfer::appearanceFromJson(json).value();
}

TEST(PreIntegrationTable, ConstantSegmentIsPointClassification) {
    const auto app =
        appearance("[[0, 0.2], [1000, 0.6]]", "[[0, 0.2, 0.4, 0.6], [1000, 1, 0.8, 0.1]]");
    for (double step : {0.25, 0.5, 1.0, 2.0}) {
        const auto t = PreIntegrationTable::build(app, 0, 1000, step);
        for (double v : {0.0, 250.0, 1000.0 * 101 / (PreIntegrationTable::kSize - 1), 1000.0}) {
            std::array<float, 4> rgba{};
            ASSERT_TRUE(t.visible(float(v), float(v), rgba)) << v;
            const double a = 0.2 + 0.4 * v / 1000;
            EXPECT_NEAR(rgba[3], transfer::correctOpacity(a, step, 1.0), 1e-5) << v << " " << step;
            const auto c = app.color.evaluate(v);
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(rgba[std::size_t(k)], transfer::srgbToLinear(c[std::size_t(k)]), 1e-5);
        }
    }
}

TEST(PreIntegrationTable, RampAcrossAStepComposites) {
    // Opacity 0.5 per mm everywhere, colour red below 500 and blue above: a segment from 250
    // to 750 is half red, then half blue behind it.
    const auto app =
        appearance("[[0, 0.5], [1000, 0.5]]",
                   "[[0, 1, 0, 0], [499.999, 1, 0, 0], [500, 0, 0, 1], [1000, 0, 0, 1]]");
    const double step = 0.8;
    const auto t = PreIntegrationTable::build(app, 0, 1000, step);
    const double half = transfer::correctOpacity(0.5, step / 2, 1.0);
    const double alpha = 1 - (1 - half) * (1 - half);
    std::array<float, 4> rgba{};
    const float lo = 250.0f, hi = 750.0f;
    // The table splits a segment into one piece per grid step: the step's position along the
    // segment is known to a piece.
    const double tol = 1.0 / ((hi - lo) * (PreIntegrationTable::kSize - 1) / 1000.0);
    ASSERT_TRUE(t.visible(lo, hi, rgba));
    EXPECT_NEAR(rgba[3], alpha, 1e-4);
    EXPECT_NEAR(rgba[0], half / alpha, tol);               // red in front
    EXPECT_NEAR(rgba[2], (1 - half) * half / alpha, tol);  // blue behind it
    ASSERT_TRUE(t.visible(hi, lo, rgba));                  // the other way round
    EXPECT_NEAR(rgba[2], half / alpha, tol);

    // Opacity only above 500 (a step): the segment sees it for the back half of its length.
    const auto stepTf = appearance("[[0, 0], [499.999, 0], [500, 0.7], [1000, 0.7]]",
                                   "[[0, 1, 1, 1], [1000, 1, 1, 1]]");
    const auto s = PreIntegrationTable::build(stepTf, 0, 1000, step);
    ASSERT_TRUE(s.visible(lo, hi, rgba));
    EXPECT_NEAR(rgba[3], transfer::correctOpacity(0.7, step / 2, 1.0), tol);
    // A ramp that never reaches the step is invisible; one that crosses it is not.
    EXPECT_FALSE(s.visible(100.0f, 400.0f, rgba));
    EXPECT_TRUE(s.visible(400.0f, 900.0f, rgba));
}

TEST(PreIntegrationTable, UsedForThinOpacityRunsOnly) {
    // The issue-16 narrow band (40 HU of a 4000 HU domain) is thin; the CT presets are not.
    const auto band = appearance("[[-1000, 0], [399, 0], [400, 1], [440, 1], [441, 0], [3000, 0]]",
                                 "[[0, 1, 1, 1], [1000, 1, 1, 1]]");
    EXPECT_TRUE(hasThinOpacityRun(band));
    EXPECT_TRUE(preintegrates(RenderMode::Composite, band, false));
    EXPECT_FALSE(preintegrates(RenderMode::Composite, band, true));  // the reference never
    EXPECT_FALSE(preintegrates(RenderMode::Mip, band, false));
    for (const auto& name : transfer::presetNames()) {
        const auto app = transfer::loadPreset(name).value();
        std::printf("%s: %s\n", name.c_str(), hasThinOpacityRun(app) ? "thin" : "smooth");
        if (name == "ct-bone" || name == "ct-skin-bone")
            EXPECT_FALSE(hasThinOpacityRun(app)) << name;
    }
}

}  // namespace
}  // namespace lucent::render
