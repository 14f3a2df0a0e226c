// flyThrough: eyes at even arc length along the smoothed path, looking ahead along it, the
// up vector carried by parallel transport; on a bent air tube every eye stays in the lumen.
#include <gtest/gtest.h>
#include <lucent/endoscopy/centerline.h>
#include <lucent/endoscopy/fly_through.h>
#include <lucent/volume/sampling.h>

#include <cmath>
#include <optional>

namespace lucent::endoscopy {
namespace {

// A quarter circle of radius 30 mm in the z = 0 plane, from (30, 0, 0) to (0, 30, 0).
std::vector<Vec3d> arc(int points = 91) {
    std::vector<Vec3d> out;
    for (int i = 0; i < points; ++i) {
        const double a = M_PI / 2 * i / (points - 1);
        out.push_back({30 * std::cos(a), 30 * std::sin(a), 0});
    }
    return out;
}

TEST(FlyThrough, FramesAreEvenlySpacedAndLookAheadAlongThePath) {
    FlyOptions o;
    o.frames = 11;
    o.smoothingMm = 0;
    o.lookAheadMm = 5;
    const auto frames = flyThrough(arc(), o).value();
    ASSERT_EQ(frames.size(), 11u);
    EXPECT_LT(length(frames.front().eye - Vec3d{30, 0, 0}), 1e-6);
    EXPECT_LT(length(frames.back().eye - Vec3d{0, 30, 0}), 1e-6);
    // Equal steps along the arc (chords of equal arcs are equal): 47.1 mm / 10.
    const double chord = 2 * 30 * std::sin(M_PI / 4 / 10);
    for (std::size_t f = 1; f < frames.size(); ++f)
        EXPECT_NEAR(length(frames[f].eye - frames[f - 1].eye), chord, 0.02);
    for (const auto& f : frames) {
        EXPECT_NEAR(std::hypot(f.eye.x, f.eye.y), 30, 0.05);  // on the arc
        const Vec3d forward = normalize(f.lookAt - f.eye);
        EXPECT_NEAR(length(f.lookAt - f.eye), 5, 1e-9);
        EXPECT_NEAR(dot(forward, f.up), 0, 1e-9);
        EXPECT_NEAR(length(f.up), 1, 1e-9);
        // Ahead along the circle: counter-clockwise, the tangent (-y, x) / r.
        const Vec3d tangent = normalize(Vec3d{-f.eye.y, f.eye.x, 0});
        EXPECT_GT(dot(forward, tangent), 0.99);
    }
}

TEST(FlyThrough, UpStaysSuperiorOnAFlatTurnAndNeverFlipsOnAHelix) {
    FlyOptions o;
    o.frames = 40;
    // In the z = 0 plane the transported up stays exactly +z (the turn is about it).
    const auto flat = flyThrough(arc(), o).value();
    for (const auto& f : flat) EXPECT_NEAR(f.up.z, 1, 1e-6);
    // A helix climbing two turns: consecutive ups change little (no flips or spins).
    std::vector<Vec3d> helix;
    for (int i = 0; i <= 400; ++i) {
        const double a = 4 * M_PI * i / 400;
        helix.push_back({20 * std::cos(a), 20 * std::sin(a), 10 * a});
    }
    o.frames = 200;
    const auto frames = flyThrough(helix, o).value();
    for (std::size_t f = 1; f < frames.size(); ++f)
        EXPECT_GT(dot(frames[f].up, frames[f - 1].up), 0.95) << f;
}

TEST(FlyThrough, AGivenUpIsTheFirstFramesAndAVerticalStartLooksAnteriorUp) {
    FlyOptions o;
    o.frames = 2;
    o.up = Vec3d{0, 0, -3};
    EXPECT_NEAR(flyThrough(arc(), o).value().front().up.z, -1, 1e-9);
    o.up.reset();
    const auto down = flyThrough({{0, 0, 0}, {0, 0, -50}}, o).value();
    EXPECT_NEAR(down.front().up.y, -1, 1e-9);
}

TEST(FlyThrough, BadInputsAreRefused) {
    auto code = [](const std::vector<Vec3d>& path,
                   const FlyOptions& o) -> std::optional<ErrorCode> {
        auto r = flyThrough(path, o);
        if (r)
            return std::nullopt;
        return r.error().code;
    };
    FlyOptions o;
    EXPECT_EQ(code({}, o), ErrorCode::InvalidArgument);
    EXPECT_EQ(code({{1, 2, 3}}, o), ErrorCode::InvalidArgument);
    EXPECT_EQ(code({{1, 2, 3}, {1, 2, 3}}, o), ErrorCode::InvalidArgument);
    EXPECT_EQ(code({{0, 0, 0}, {NAN, 0, 0}}, o), ErrorCode::InvalidArgument);
    EXPECT_EQ(code({{0, 0, 0}, {1e308, 0, 0}, {-1e308, 0, 0}}, o), ErrorCode::InvalidArgument);
    for (int frames : {0, -1, kMaxFlyFrames + 1}) {
        FlyOptions bad;
        bad.frames = frames;
        EXPECT_EQ(code(arc(), bad), ErrorCode::InvalidArgument) << frames;
    }
    for (double ahead : {0.0, -1.0, double(NAN), double(INFINITY)}) {
        FlyOptions bad;
        bad.lookAheadMm = ahead;
        EXPECT_EQ(code(arc(), bad), ErrorCode::InvalidArgument) << ahead;
    }
    FlyOptions parallelUp;
    parallelUp.up = Vec3d{0, -2, 0};  // along the straight path's view
    EXPECT_EQ(code({{0, 0, 0}, {0, 50, 0}}, parallelUp), ErrorCode::InvalidArgument);
    FlyOptions zeroUp;
    zeroUp.up = Vec3d{0, 0, 0};
    EXPECT_EQ(code(arc(), zeroUp), ErrorCode::InvalidArgument);
    EXPECT_FALSE(code(arc(), FlyOptions{}).has_value());
}

TEST(FlyThrough, EveryEyeAlongABentTubesCentreLineIsInTheLumen) {
    // Soft tissue with an air tube (radius 5 mm) bent a quarter turn of radius 30 mm.
    VolumeGeometry g;
    g.dims = {48, 48, 20};
    g.originMm = {-6, -6, -9.5};
    Volume v = Volume::create(g, VoxelType::Int16).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k)
        for (std::int64_t j = 0; j < g.dims.y; ++j)
            for (std::int64_t i = 0; i < g.dims.x; ++i) {
                const Vec3d p = w.apply({double(i), double(j), double(k)});
                const double a = std::atan2(p.y, p.x);
                const double toArc =
                    a >= 0 && a <= M_PI / 2
                        ? std::hypot(std::hypot(p.x, p.y) - 30, p.z)
                        : std::min(length(p - Vec3d{30, 0, 0}), length(p - Vec3d{0, 30, 0}));
                v.setValue(i, j, k, toArc < 5 ? -1000 : 40);
            }
    const auto path = findCenterline(v, {30, 1, 0}, {1, 30, 0}).value();
    FlyOptions o;
    o.frames = 50;
    const auto frames = flyThrough(path, o).value();
    ASSERT_EQ(frames.size(), 50u);
    const Affine3 indexFromWorld = v.geometry().indexFromWorld();
    for (const auto& f : frames) {
        const double value = sampleVolume(v, indexFromWorld.apply(f.eye), Interpolation::Trilinear);
        EXPECT_LT(value, -900) << f.eye.x << "," << f.eye.y << "," << f.eye.z;
        EXPECT_NEAR(std::hypot(std::hypot(f.eye.x, f.eye.y) - 30, f.eye.z), 0, 1.5);
    }
}

}  // namespace
}  // namespace lucent::endoscopy
