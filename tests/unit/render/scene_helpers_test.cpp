// The library pieces both front ends use instead of their own copies: mode and view names,
// the mode a render takes, isosurface styling, the default sample distance.
#include <gtest/gtest.h>
#include <lucent/render/render_options.h>

namespace lucent::render {
namespace {

TEST(SceneHelpers, ModeAndViewNamesRoundTrip) {
    for (const auto m : kRenderModes) EXPECT_EQ(renderModeFromString(toString(m)), m);
    for (const auto v : kStandardViews) EXPECT_EQ(standardViewFromString(toString(v)), v);
    EXPECT_EQ(renderModeNames(), "composite, mip, minip, average, isosurface");
    EXPECT_EQ(standardViewNames(), "anterior, posterior, left, right, superior, inferior");
}

TEST(SceneHelpers, ModeComesFromTheOptionsThenTheAppearance) {
    RenderOptions o;
    transfer::Appearance a;
    EXPECT_EQ(renderModeFor(o, a).value(), RenderMode::Composite);
    a.defaultMode = "mip";
    EXPECT_EQ(renderModeFor(o, a).value(), RenderMode::Mip);
    o.mode = RenderMode::Average;
    EXPECT_EQ(renderModeFor(o, a).value(), RenderMode::Average);
    o.mode.reset();
    a.defaultMode = "xray";
    EXPECT_EQ(renderModeFor(o, a).error().code, ErrorCode::InvalidArgument);
    EXPECT_TRUE(modeDrawsPlanes(RenderMode::Isosurface));
    EXPECT_FALSE(modeDrawsPlanes(RenderMode::Mip));
}

TEST(SceneHelpers, IsoSurfacesSortedHighestOpaque) {
    transfer::ColorTransferFunction color;
    const auto s = isoSurfacesFor({300, -400, 100}, color);
    ASSERT_EQ(s.size(), 3u);
    EXPECT_EQ(s[0].value, -400);
    EXPECT_EQ(s[2].value, 300);
    EXPECT_EQ(s[0].opacity, 0.5);
    EXPECT_EQ(s[1].opacity, 0.5);
    EXPECT_EQ(s[2].opacity, 1.0);
    EXPECT_EQ(s[1].rgb, color.evaluate(100));
}

TEST(SceneHelpers, DefaultSampleDistanceIsHalfTheSmallestSpacing) {
    VolumeGeometry g;
    g.dims = {4, 4, 4};
    g.spacingMm = {0.8, 0.6, 2.0};
    const auto v = Volume::create(g, VoxelType::Int16).value();
    RenderOptions o;
    EXPECT_DOUBLE_EQ(sampleDistanceMm(v, o), 0.3);
    o.reference = true;
    EXPECT_DOUBLE_EQ(sampleDistanceMm(v, o), 0.3 / 8);
    o.sampleDistanceMm = 1;
    EXPECT_DOUBLE_EQ(sampleDistanceMm(v, o), 1.0 / 8);
}

}  // namespace
}  // namespace lucent::render
