// `--planes`: the orthogonal planes drawn in 3D show the volume's values through the window.
#include <gtest/gtest.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>

#include <cmath>

namespace lucent::render {

namespace {

// value = j (the posterior index): constant on every coronal plane.
std::shared_ptr<const Volume> rampAlongY() {
    VolumeGeometry g;
    g.dims = {32, 32, 32};
    auto v = Volume::create(g, VoxelType::Float32);
    EXPECT_TRUE(v);
    for (std::int64_t k = 0; k < 32; ++k) {
        for (std::int64_t j = 0; j < 32; ++j) {
            for (std::int64_t i = 0; i < 32; ++i) v->setValue(i, j, k, double(j));
        }
    }
    return std::make_shared<const Volume>(std::move(v).value());
}

}  // namespace

TEST(OrthogonalPlanes, CoronalPlaneFacingTheCameraShowsTheWindowedValue) {
    auto volume = rampAlongY();
    RenderOptions o;
    o.width = o.height = 64;
    o.parallel = true;
    o.view = StandardView::Anterior;  // looks along +y: the coronal plane faces the camera
    o.planes = true;
    o.planesOnly = true;
    o.planesPointMm = Vec3d{15.5, 10.5, 15.5};
    o.planesWindow = transfer::ValueInterval{0, 31};
    o.transparent = true;  // background alpha 0: opaque pixels are plane pixels
    auto setup = buildScene(volume, o);
    ASSERT_TRUE(setup) << setup.error().describe();
    auto result = renderImage(setup->scene, setup->params);
    ASSERT_TRUE(result) << result.error().describe();
    // Trilinear value on y = 10.5 is 10.5 everywhere; grey 10.5 / 31 in sRGB.
    const int expected = int(std::lround(255.0 * 10.5 / 31.0));
    int matching = 0, opaque = 0;
    for (int y = 0; y < 64; ++y) {
        for (int x = 0; x < 64; ++x) {
            const auto px = result->image.pixel(x, y);
            if (px[3] != 255)
                continue;
            ++opaque;
            if (std::abs(int(px[0]) - expected) <= 1 && px[0] == px[1] && px[1] == px[2])
                ++matching;
        }
    }
    EXPECT_GT(opaque, 64 * 64 / 4);          // the plane covers a good part of the image
    EXPECT_GE(matching, opaque * 95 / 100);  // all but the edge-on axial/sagittal lines
}

TEST(OrthogonalPlanes, NeedCompositeOrIsosurfaceMode) {
    auto volume = rampAlongY();
    RenderOptions o;
    o.mode = RenderMode::Mip;
    o.planes = true;
    auto setup = buildScene(volume, o);
    ASSERT_FALSE(setup);
    EXPECT_EQ(setup.error().code, ErrorCode::InvalidArgument);
}

}  // namespace lucent::render
