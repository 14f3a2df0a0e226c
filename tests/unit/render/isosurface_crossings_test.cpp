// The isosurface kernel composites every surface a ray crosses, however many fall between two
// samples, and the renderer refuses more iso values than it supports.
#include <gtest/gtest.h>
#include <lucent/render/renderer.h>

#include <cmath>

#include "render_test_util.h"

namespace lucent::render {
namespace {

using testutil::axisCamera;
using testutil::makeVolume;

// A 16^3 unit-spaced volume, 0 below z = 8 and 1000 from there: along the axis camera's rays
// the trilinear field rises through every value in (0, 1000) between z = 7 and 8. With a 4 mm
// step and no jitter the samples sit at z = 1.5, 5.5, 9.5, ..., so one step crosses all
// the iso values at once.
Scene stepScene(int isoCount, double opacity) {
    VolumeGeometry g;
    g.dims = {16, 16, 16};
    Scene s;
    s.volume = makeVolume(g, [](const Vec3d& p) { return p.z >= 8 ? 1000.0 : 0.0; });
    s.appearance.shading.enabled = false;
    s.mode = RenderMode::Isosurface;
    for (int k = 0; k < isoCount; ++k) {
        const double value = 1000.0 * (k + 0.5) / isoCount;
        s.isosurfaces.push_back({value, {1, 1, 1}, opacity});
    }
    s.camera = axisCamera(*s.volume);
    s.quality.sampleDistanceMm = 4.0;
    s.quality.jitter = false;
    return s;
}

TEST(IsosurfaceCrossings, AllSurfacesBetweenTwoSamplesAreComposited) {
    for (const int isoCount : {9, 10, 20, kMaxIsoSurfaces}) {
        for (const bool reference : {false, true}) {
            const double opacity = 0.02;
            const Scene s = stepScene(isoCount, opacity);
            RenderParams p;
            p.width = p.height = 16;
            p.reference = reference;
            auto r = renderImage(s, p);
            ASSERT_TRUE(r) << r.error().describe();
            // Each surface lets 1 - opacity of the light through.
            const double expected = 1.0 - std::pow(1.0 - opacity, isoCount);
            EXPECT_NEAR(r->values[8 * 16 + 8], expected, 1e-5)
                << isoCount << " iso values, reference " << reference;
        }
    }
}

TEST(IsosurfaceCrossings, MoreIsoValuesThanTheLimitAreRefused) {
    const Scene s = stepScene(kMaxIsoSurfaces + 1, 0.02);
    RenderParams p;
    p.width = p.height = 16;
    auto r = renderImage(s, p);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(r.error().message.find(std::to_string(kMaxIsoSurfaces + 1) + " iso values"),
              std::string::npos)
        << r.error().message;
    // The appearance's iso values count when the scene has none of its own.
    Scene fromAppearance = s;
    fromAppearance.appearance.isosurfaces = fromAppearance.isosurfaces;
    fromAppearance.isosurfaces.clear();
    auto a = renderImage(fromAppearance, p);
    ASSERT_FALSE(a);
    EXPECT_EQ(a.error().code, ErrorCode::InvalidArgument);
    Renderer renderer;
    EXPECT_FALSE(renderer.render(s, p));
}

}  // namespace
}  // namespace lucent::render
