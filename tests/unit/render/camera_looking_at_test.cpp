// cameraLookingAt: the endoscopy camera, checked against hand-computed bases.
#include <gtest/gtest.h>
#include <lucent/render/camera.h>

namespace lucent::render {
namespace {

TEST(CameraLookingAt, LooksFromTheEyeWithSuperiorUp) {
    auto camera = cameraLookingAt({10, 20, 30}, {10, 40, 30});
    ASSERT_TRUE(camera) << camera.error().message;
    EXPECT_EQ(camera->position.y, 20);
    EXPECT_FALSE(camera->parallel);
    EXPECT_DOUBLE_EQ(camera->viewAngleDeg, 90);
    EXPECT_NEAR(camera->up().z, 1, 1e-12);
    // Looking towards +y (posterior) from the front: the patient's left (+x) is on the right.
    EXPECT_NEAR(camera->right().x, 1, 1e-12);
    // The centre ray starts at the eye and points at the look-at point.
    const Ray ray = camera->generateRay(0, 0, 1);
    EXPECT_NEAR(ray.direction.y, 1, 1e-12);
    EXPECT_EQ(ray.origin.x, 10);
}

TEST(CameraLookingAt, AVerticalViewTakesAnteriorUp) {
    auto camera = cameraLookingAt({0, 0, 0}, {0, 0, -5});
    ASSERT_TRUE(camera);
    EXPECT_NEAR(camera->up().y, -1, 1e-12);
}

TEST(CameraLookingAt, RefusesDegenerateInput) {
    EXPECT_FALSE(cameraLookingAt({1, 1, 1}, {1, 1, 1}));
    EXPECT_FALSE(cameraLookingAt({0, 0, 0}, {0, 0, 1}, Vec3d{0, 0, 2}));
    EXPECT_FALSE(cameraLookingAt({0, 0, 0}, {0, 1, 0}, std::nullopt, 0));
    EXPECT_FALSE(cameraLookingAt({0, 0, 0}, {0, 1, 0}, std::nullopt, 180));
    EXPECT_FALSE(cameraLookingAt({0, 0, 0}, {0, 1e300 * 1e300, 0}));
}

}  // namespace
}  // namespace lucent::render
