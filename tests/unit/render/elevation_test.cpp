// Camera elevation through the poles (issue 12, item 12): view-up stays a unit vector
// perpendicular to the view direction, so 90 degrees is the superior view (rolled 180).
#include <gtest/gtest.h>
#include <lucent/render/camera.h>

#include <cmath>

namespace lucent::render {

namespace {
Box3 box() {
    return Box3{{-50, -60, -70}, {50, 60, 70}};
}

void expectNear(const Vec3d& a, const Vec3d& b) {
    EXPECT_NEAR(a.x, b.x, 1e-9);
    EXPECT_NEAR(a.y, b.y, 1e-9);
    EXPECT_NEAR(a.z, b.z, 1e-9);
}
}  // namespace

TEST(Elevation, ViewUpStaysPerpendicularThroughThePoles) {
    for (double deg :
         {-270.0, -90.0, -45.0, 0.0, 30.0, 89.999, 90.0, 90.001, 180.0, 270.0, 450.0}) {
        CameraSpec spec;
        spec.elevationDeg = deg;
        const Camera cam = makeCamera(box(), spec, 1.0);
        SCOPED_TRACE(deg);
        EXPECT_NEAR(length(cam.viewUp), 1.0, 1e-9);
        EXPECT_NEAR(dot(cam.viewUp, cam.forward()), 0.0, 1e-9);
    }
}

TEST(Elevation, NinetyIsSuperiorRolledHalfATurnAndMinusNinetyIsInferior) {
    CameraSpec up;
    up.elevationDeg = 90;
    CameraSpec superior;
    superior.view = StandardView::Superior;
    superior.rollDeg = 180;
    const Camera a = makeCamera(box(), up, 1.0), b = makeCamera(box(), superior, 1.0);
    expectNear(a.forward(), {0, 0, -1});
    expectNear(a.forward(), b.forward());
    expectNear(a.up(), b.up());
    expectNear(a.up(),
               {0, 1, 0});  // posterior at the top: the camera rose over the head from the front

    CameraSpec down;
    down.elevationDeg = -90;
    CameraSpec inferior;
    inferior.view = StandardView::Inferior;
    const Camera c = makeCamera(box(), down, 1.0), d = makeCamera(box(), inferior, 1.0);
    expectNear(c.forward(), d.forward());
    expectNear(c.up(), d.up());
}

}  // namespace lucent::render
