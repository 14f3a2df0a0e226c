// Motorised sweeps against their analytic motion.
#include <gtest/gtest.h>
#include <lucent/ultrasound/motorized_sweep.h>

#include <cmath>
#include <numbers>

namespace lucent::ultrasound {
namespace {

TEST(MotorizedSweep, LinearFramesAreStepApartAndTilted) {
    auto frames = placeSweep(4, {SweepKind::Linear, 2.5, 30, 0, 0.5});
    ASSERT_TRUE(frames) << frames.error().message;
    ASSERT_EQ(frames->size(), 4u);
    // Pixel (10, 20) of frame 3: (5, 10 cos 30, 3 * 2.5 + 10 sin 30) mm.
    const Vec3d p = (*frames)[3].imageToReference.apply({10, 20, 0});
    EXPECT_NEAR(p.x, 5, 1e-12);
    EXPECT_NEAR(p.y, 10 * std::cos(std::numbers::pi / 6), 1e-12);
    EXPECT_NEAR(p.z, 7.5 + 10 * std::sin(std::numbers::pi / 6), 1e-12);
}

TEST(MotorizedSweep, FanFramesTurnAboutTheTransducerFace) {
    auto frames = placeSweep(3, {SweepKind::Fan, 1, 0, 60, 1});
    ASSERT_TRUE(frames);
    // The first frame at -30 degrees, the middle one upright, the last at +30; the top row
    // (the transducer face, j = 0) stays put.
    const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
    const Vec3d first = (*frames)[0].imageToReference.apply({3, 10, 0});
    EXPECT_NEAR(first.y, 10 * c, 1e-12);
    EXPECT_NEAR(first.z, -10 * s, 1e-12);
    const Vec3d middle = (*frames)[1].imageToReference.apply({3, 10, 0});
    EXPECT_NEAR(middle.z, 0, 1e-12);
    const Vec3d face = (*frames)[2].imageToReference.apply({3, 0, 0});
    EXPECT_NEAR(length(face - Vec3d{3, 0, 0}), 0, 1e-12);
}

TEST(MotorizedSweep, RefusesNonsense) {
    EXPECT_FALSE(placeSweep(1, {}));
    EXPECT_FALSE(placeSweep(5, {SweepKind::Linear, 0, 0, 0, 1}));
    EXPECT_FALSE(placeSweep(5, {SweepKind::Linear, std::nan(""), 0, 0, 1}));
    EXPECT_FALSE(placeSweep(5, {SweepKind::Fan, 1, 0, 0, 1}));
    EXPECT_FALSE(placeSweep(5, {SweepKind::Fan, 1, 0, 60, -1}));
}

}  // namespace
}  // namespace lucent::ultrasound
