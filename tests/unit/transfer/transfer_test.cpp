#include <gtest/gtest.h>
#include <lucent/transfer/appearance.h>
#include <lucent/transfer/lookup_table.h>
#include <lucent/transfer/presets.h>
#include <support/test_support.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace lucent::transfer {
namespace {

TEST(PiecewiseFunction, LinearBetweenPointsClampedOutside) {
    PiecewiseFunction f({{100, 0.5}, {0, 0.0}, {200, 1.0}});  // unsorted on purpose
    EXPECT_DOUBLE_EQ(f.evaluate(-50), 0.0);
    EXPECT_DOUBLE_EQ(f.evaluate(50), 0.25);
    EXPECT_DOUBLE_EQ(f.evaluate(100), 0.5);
    EXPECT_DOUBLE_EQ(f.evaluate(150), 0.75);
    EXPECT_DOUBLE_EQ(f.evaluate(1e9), 1.0);
    f.addPoint(100, 0.1);  // replaces the point at 100
    EXPECT_EQ(f.points().size(), 3u);
    EXPECT_DOUBLE_EQ(f.evaluate(100), 0.1);
    EXPECT_DOUBLE_EQ(PiecewiseFunction().evaluate(3), 0.0);
}

TEST(PiecewiseFunction, PositiveRanges) {
    const PiecewiseFunction f(
        {{-1000, 0}, {-500, 0}, {-400, 0.3}, {-100, 0}, {200, 0}, {300, 0.5}});
    const auto r = f.positiveRanges();
    ASSERT_EQ(r.size(), 2u);
    EXPECT_DOUBLE_EQ(r[0].lower, -500);
    EXPECT_DOUBLE_EQ(r[0].upper, -100);
    EXPECT_DOUBLE_EQ(r[1].lower, 200);
    EXPECT_TRUE(std::isinf(r[1].upper));  // the last value clamps to +infinity
    // Every value outside the ranges evaluates to zero.
    for (double v = -1200; v < 600; v += 0.5) {
        bool inside = false;
        for (auto iv : r) inside = inside || (v >= iv.lower && v <= iv.upper);
        if (!inside) {
            EXPECT_EQ(f.evaluate(v), 0.0) << v;
        }
    }
}

TEST(ColorTransferFunction, InterpolatesComponents) {
    const ColorTransferFunction c({{0, {0, 0, 1}}, {100, {1, 0.5, 0}}});
    const auto mid = c.evaluate(50);
    EXPECT_DOUBLE_EQ(mid[0], 0.5);
    EXPECT_DOUBLE_EQ(mid[1], 0.25);
    EXPECT_DOUBLE_EQ(mid[2], 0.5);
    EXPECT_EQ(c.evaluate(-10), (std::array<double, 3>{0, 0, 1}));
    EXPECT_EQ(c.evaluate(500), (std::array<double, 3>{1, 0.5, 0}));
}

TEST(Appearance, JsonRoundTrip) {
    Appearance a;
    a.name = "x";
    a.description = "test";
    a.defaultMode = "mip";
    a.scalarOpacity = PiecewiseFunction({{0, 0}, {100, 0.5}});
    a.color = ColorTransferFunction({{0, {0.1, 0.2, 0.3}}, {100, {1, 1, 1}}});
    a.gradientOpacity = PiecewiseFunction({{0, 0.2}, {50, 1}});
    a.shading.ambient = 0.3;
    a.referenceStepMm = 2;
    a.window = ValueInterval{-10, 90};
    a.isosurfaces = {{50, {1, 0, 0}, 0.5}};
    auto back = appearanceFromJson(appearanceToJson(a));
    ASSERT_TRUE(back) << back.error().describe();
    EXPECT_EQ(*back, a);
}

TEST(Appearance, RejectsBadJsonWithClearErrors) {
    struct Case {
        const char* text;
        const char* fragment;
    };
    for (const Case& c :
         {Case{"{", "not valid JSON"}, Case{"[1]", "JSON object"},
          Case{R"({"scalarOpacity": [[0, 2]]})", "0..1"},
          Case{R"({"scalarOpacity": [[0, 1]], "bogus": 1})", "unknown key"},
          Case{R"({"color": [[0, 1, 1, 1]]})", "required"},
          Case{R"({"scalarOpacity": [[0, 1]], "mode": "fancy"})", "mode"},
          Case{R"({"scalarOpacity": [[0, 1]], "referenceStepMm": -1})", "positive"}}) {
        auto r = appearanceFromJson(c.text, "tf.json");
        ASSERT_FALSE(r) << c.text;
        EXPECT_EQ(r.error().code, ErrorCode::InvalidFormat);
        EXPECT_NE(r.error().describe().find(c.fragment), std::string::npos) << r.error().describe();
        EXPECT_NE(r.error().describe().find("tf.json"), std::string::npos);
    }
}

TEST(Appearance, ShiftAndFractionResolution) {
    Appearance a;
    a.relativeToRange = true;
    a.scalarOpacity = PiecewiseFunction({{0.25, 0}, {0.75, 1}});
    a.color.addPoint(0.5, 1, 1, 1);
    a.window = ValueInterval{0, 1};
    a.isosurfaces = {{0.5, {1, 1, 1}, 1}};
    Appearance r = a.resolvedFor({0, 200});
    EXPECT_FALSE(r.relativeToRange);
    EXPECT_DOUBLE_EQ(r.scalarOpacity.points()[0].x, 50);
    EXPECT_DOUBLE_EQ(r.scalarOpacity.points()[1].x, 150);
    EXPECT_DOUBLE_EQ(r.window->upper, 200);
    EXPECT_DOUBLE_EQ(r.isosurfaces[0].value, 100);
    r.shift(10);
    EXPECT_DOUBLE_EQ(r.scalarOpacity.evaluate(110), 0.5);
    EXPECT_DOUBLE_EQ(r.color.points()[0].x, 110);
    EXPECT_DOUBLE_EQ(r.window->lower, 10);
    EXPECT_DOUBLE_EQ(r.isosurfaces[0].value, 110);
}

TEST(LookupTable, MatchesFunctionsAndCorrectsOpacity) {
    Appearance a;
    a.scalarOpacity = PiecewiseFunction({{-1000, 0}, {0, 0}, {500, 0.6}, {1000, 0.2}});
    a.color = ColorTransferFunction({{0, {0.2, 0.4, 0.6}}, {1000, {1, 0.5, 0}}});
    a.referenceStepMm = 1.0;
    const double step = 0.25;
    const auto lut = BakedLookupTable::bake(a, step);
    for (double v = -1200; v <= 1200; v += 7.3) {
        const auto e = lut.lookup(float(v));
        const double alpha = 1 - std::pow(1 - a.scalarOpacity.evaluate(v), step / 1.0);
        EXPECT_NEAR(e[3], alpha, 2e-4) << v;
        const auto c = a.color.evaluate(v);
        EXPECT_NEAR(e[0], srgbToLinear(c[0]), 2e-3) << v;
    }
    EXPECT_DOUBLE_EQ(correctOpacity(0.5, 2.0, 1.0), 0.75);
    EXPECT_DOUBLE_EQ(correctOpacity(0.0, 2.0, 1.0), 0.0);
}

TEST(Srgb, RoundTrip) {
    for (double c = 0; c <= 1.0; c += 0.01) EXPECT_NEAR(linearToSrgb(srgbToLinear(c)), c, 1e-12);
    EXPECT_NEAR(srgbToLinear(0.5), 0.214041, 1e-6);  // IEC 61966-2-1
}

TEST(Presets, TheRequiredPresetsExistParseAndDescribeThemselves) {
    const std::vector<std::string> required = {
        "ct-bone",      "ct-skin-bone", "ct-soft-tissue", "ct-lung",     "ct-angio", "ct-mip",
        "ct-endoscopy", "mr-default",   "mr-angio",       "mr-t1-brain", "us-fetal", "generic"};
    const auto names = presetNames();
    for (const auto& n : required) {
        EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
    }
    for (const auto& n : names) {
        auto p = loadPreset(n);
        ASSERT_TRUE(p) << n << ": " << p.error().describe();
        EXPECT_EQ(p->name, n);
        EXPECT_FALSE(p->description.empty()) << n;
        EXPECT_EQ(p->description.find('\n'), std::string::npos) << n;
        EXPECT_FALSE(p->visibleValueRanges().empty()) << n;
    }
    EXPECT_EQ(loadPreset("ct-mip")->defaultMode, "mip");
    EXPECT_TRUE(loadPreset("generic")->relativeToRange);
}

TEST(Presets, EmbeddedTextMatchesTheDataFiles) {
    for (const auto& s : presetSources()) {
        const auto path =
            test::sourceDir() / "src/transfer/presets" / (std::string(s.name) + ".json");
        std::ifstream in(path, std::ios::binary);
        ASSERT_TRUE(in) << path;
        std::ostringstream text;
        text << in.rdbuf();
        EXPECT_EQ(text.str(), std::string(s.json))
            << s.name << ": run python3 src/transfer/presets/embed.py after editing a preset";
    }
}

TEST(Presets, UnknownNameListsTheNames) {
    auto p = loadPreset("ct-nope");
    ASSERT_FALSE(p);
    EXPECT_EQ(p.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(p.error().message.find("ct-skin-bone"), std::string::npos);
    EXPECT_NE(p.error().message.find("generic"), std::string::npos);
}

TEST(Presets, AutomaticChoice) {
    auto volume = Volume::create({{4, 4, 4}}, VoxelType::Int16);
    ASSERT_TRUE(volume);
    volume->info().modality = "CT";
    EXPECT_EQ(autoPresetName(*volume, {0, 255}), "ct-skin-bone");
    volume->info().modality = "";
    EXPECT_EQ(autoPresetName(*volume, {-1024, 3000}), "ct-skin-bone");  // HU-like range
    EXPECT_EQ(autoPresetName(*volume, {0, 255}), "generic");
    volume->info().modality = "MR";
    EXPECT_EQ(autoPresetName(*volume, {0, 800}), "mr-default");
    volume->info().modality = "US";
    EXPECT_EQ(autoPresetName(*volume, {0, 255}), "us-fetal");
    volume->info().modality = "";
    volume->info().sourceFormat = "nifti";
    EXPECT_EQ(autoPresetName(*volume, {0, 800}), "mr-default");  // guessed
}

}  // namespace
}  // namespace lucent::transfer

namespace lucent::transfer {
namespace {

// The table-driven encoder against the formula it replaces, on a dense sweep of [0, 1.2], just
// below and above each code's threshold, and the edge values.
TEST(Srgb, ByteEncoderEqualsRoundedCurve) {
    auto oracle = [](double c) {
        if (!(c > 0))
            return 0;
        return int(std::lround(std::clamp(linearToSrgb(c), 0.0, 1.0) * 255.0));
    };
    int mismatches = 0;
    auto check = [&](double c) {
        if (int(linearToSrgbByte(c)) != oracle(c) && ++mismatches <= 5) {
            ADD_FAILURE() << "c = " << c << ": " << int(linearToSrgbByte(c)) << " vs " << oracle(c);
        }
    };
    for (int i = 0; i <= 1200000; ++i) check(i * 1e-6);
    for (int k = 1; k <= 255; ++k) {
        // The linear value whose code first reaches k, found by bisection on the oracle.
        double lo = 0, hi = 1;
        while (std::nextafter(lo, hi) < hi) {
            const double mid = lo + 0.5 * (hi - lo);
            (oracle(mid) >= k ? hi : lo) = mid;
        }
        for (double c : {std::nextafter(hi, 0.0), hi, std::nextafter(hi, 2.0)}) check(c);
    }
    for (double c :
         {-1.0, 0.0, 1.0, 2.0, 1e300, std::numeric_limits<double>::quiet_NaN(),
          std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
        check(c);
    }
    EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace lucent::transfer
