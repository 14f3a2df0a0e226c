// Whole images from renderCinematic: the white furnace, agreement of its coverage with the ray
// caster's opacity (emission-absorption by ray marching), determinism across thread counts,
// and refused settings.
#include <gtest/gtest.h>
#include <lucent/cinematic/cinematic.h>
#include <lucent/render/renderer.h>

#include <cmath>
#include <fstream>

#include "support/test_support.h"

namespace lucent::cinematic {
namespace {

// A ball of value 200 in a 32^3 uint8 volume of 1.5 mm voxels (zero outside), or full.
std::shared_ptr<const Volume> ballVolume(bool full) {
    VolumeGeometry g;
    g.dims = {32, 32, 32};
    g.spacingMm = {1.5, 1.5, 1.5};
    auto v = Volume::create(g, VoxelType::UInt8);
    EXPECT_TRUE(v);
    for (int k = 0; k < 32; ++k)
        for (int j = 0; j < 32; ++j)
            for (int i = 0; i < 32; ++i) {
                const double r = std::hypot(i - 15.5, j - 15.5, k - 15.5);
                v->setValue(i, j, k, full || r < 11 ? 200 : 0);
            }
    return std::make_shared<const Volume>(std::move(*v));
}

render::Scene sceneFor(std::shared_ptr<const Volume> volume, double opacity) {
    render::Scene s;
    s.volume = volume;
    s.appearance.scalarOpacity =
        transfer::PiecewiseFunction({{0, 0}, {100, 0}, {101, opacity}, {255, opacity}});
    s.appearance.color = transfer::ColorTransferFunction({{0, 1, 1, 1}, {255, 1, 1, 1}});
    s.appearance.referenceStepMm = 1;
    s.appearance.shading = {true, 0, 1, 0, 10};
    render::CameraSpec spec;
    spec.azimuthDeg = 30;
    spec.elevationDeg = 20;
    s.camera = render::makeCamera(volume->geometry().worldBounds(), spec, 1.0);
    return s;
}

render::RenderParams sized(int n, int threads = 0) {
    render::RenderParams p;
    p.width = p.height = n;
    p.threads = threads;
    return p;
}

TEST(CinematicRender, WhiteFurnaceIsUniformlyWhite) {
    // Non-absorbing (white albedo, no surface lobe: a homogeneous volume has no gradient),
    // lit only by a uniform white environment: every path that meets the medium leaves it
    // with radiance 1, whatever it scattered.
    render::Scene scene = sceneFor(ballVolume(true), 0.08);
    CinematicSettings s;
    s.samplesPerPixel = 64;
    s.bounces = 64;
    s.keyLights.clear();
    s.environment.sky = s.environment.horizon = s.environment.ground = {1, 1, 1};
    s.environment.intensity = 1;
    auto r = renderCinematic(scene, sized(24), s);
    ASSERT_TRUE(r) << r.error().message;
    // Each pixel is one noisy estimate; the means over the thick middle (paths scatter many
    // times) and the thin rim (few times) must both be 1: no energy gained or lost per bounce.
    double radiance[2] = {0, 0}, coverage[2] = {0, 0};
    int pixels[2] = {0, 0};
    for (std::size_t i = 0; i < r->coverage.size(); ++i) {
        const double cover = r->coverage[i];
        if (cover < 0.3)
            continue;
        const int part = cover > 0.95 ? 0 : 1;
        ++pixels[part];
        coverage[part] += cover;
        for (std::size_t c = 0; c < 3; ++c) {
            radiance[part] += r->radiance[3 * i + c] / 3;
            EXPECT_NEAR(r->radiance[3 * i + c] / cover, 1.0, 0.35) << i;
        }
    }
    for (int part : {0, 1}) {
        ASSERT_GT(pixels[part], 40) << part;
        EXPECT_NEAR(radiance[part] / coverage[part], 1.0, 0.015) << part;
    }
}

TEST(CinematicRender, CoverageMatchesTheRayCastersOpacity) {
    // The chance that a camera path meets the medium is 1 - exp(-optical depth): the opacity
    // the emission-absorption ray caster composites, in its reference mode (fine steps, no
    // early termination worth speaking of), on a semi-transparent ball.
    render::Scene scene = sceneFor(ballVolume(false), 0.04);
    scene.transparentBackground = true;
    scene.quality.earlyTerminationOpacity = 1.0;
    render::RenderParams params = sized(20);
    params.reference = true;
    auto marched = render::renderImage(scene, params);
    ASSERT_TRUE(marched);
    CinematicSettings s;
    s.samplesPerPixel = 512;
    s.bounces = 0;
    auto traced = renderCinematic(scene, sized(20), s);
    ASSERT_TRUE(traced);
    double sumAbs = 0, maxAlpha = 0;
    for (std::size_t i = 0; i < traced->coverage.size(); ++i) {
        const double alpha = marched->image.rgba[4 * i + 3] / 255.0;
        maxAlpha = std::max(maxAlpha, alpha);
        sumAbs += std::abs(traced->coverage[i] - alpha);
        EXPECT_NEAR(traced->coverage[i], alpha, 4 * std::sqrt(0.25 / 512) + 0.01) << i;
    }
    EXPECT_GT(maxAlpha, 0.5);
    EXPECT_LT(sumAbs / double(traced->coverage.size()), 0.012);
}

TEST(CinematicRender, SameImageForAnyThreadCount) {
    render::Scene scene = sceneFor(ballVolume(false), 0.5);
    CinematicSettings s;
    s.samplesPerPixel = 3;
    s.seed = 42;
    auto one = renderCinematic(scene, sized(32, 1), s);
    auto two = renderCinematic(scene, sized(32, 2), s);
    auto many = renderCinematic(scene, sized(32, 5), s);
    ASSERT_TRUE(one && two && many);
    EXPECT_EQ(one->image.rgba, two->image.rgba);
    EXPECT_EQ(one->image.rgba, many->image.rgba);
    EXPECT_EQ(one->radiance, two->radiance);
    EXPECT_EQ(one->stats.collisions, many->stats.collisions);
    s.seed = 43;
    auto other = renderCinematic(scene, sized(32, 2), s);
    ASSERT_TRUE(other);
    EXPECT_NE(one->radiance, other->radiance);
}

TEST(CinematicRender, LitSideIsBrighterThanShadowedSide) {
    // An opaque ball under one key light from the camera's left and a dim environment: the
    // left half of the ball is brighter than the right.
    render::Scene scene = sceneFor(ballVolume(false), 1.0);
    render::CameraSpec spec;
    scene.camera = render::makeCamera(scene.volume->geometry().worldBounds(), spec, 1.0);
    CinematicSettings s;
    s.samplesPerPixel = 16;
    s.keyLights = {KeyLight{{-1, 0, 0.2}, {1, 1, 1}, 3, 2}};
    s.environment.intensity = 0.05;
    auto r = renderCinematic(scene, sized(32), s);
    ASSERT_TRUE(r);
    double left = 0, right = 0;
    for (int y = 8; y < 24; ++y)
        for (int x = 4; x < 28; ++x) {
            const double l = r->radiance[3 * std::size_t(y * 32 + x)];
            (x < 16 ? left : right) += l;
        }
    EXPECT_GT(left, 3 * right);
}

TEST(CinematicRender, RefusesSettingsOutOfRange) {
    render::Scene scene = sceneFor(ballVolume(false), 0.5);
    auto refused = [&](auto change) {
        CinematicSettings s;
        change(s);
        auto r = renderCinematic(scene, sized(8), s);
        return !r && r.error().code == ErrorCode::InvalidArgument;
    };
    EXPECT_TRUE(refused([](auto& s) { s.samplesPerPixel = 0; }));
    EXPECT_TRUE(refused([](auto& s) { s.samplesPerPixel = kMaxSamplesPerPixel + 1; }));
    EXPECT_TRUE(refused([](auto& s) { s.bounces = -1; }));
    EXPECT_TRUE(refused([](auto& s) { s.bounces = kMaxBounces + 1; }));
    EXPECT_TRUE(refused([](auto& s) { s.anisotropy = 1; }));
    EXPECT_TRUE(refused([](auto& s) { s.anisotropy = std::nan(""); }));
    EXPECT_TRUE(refused([](auto& s) { s.exposure = 0; }));
    EXPECT_TRUE(refused([](auto& s) { s.densityScale = INFINITY; }));
    EXPECT_TRUE(refused([](auto& s) { s.timeBudgetSeconds = -1; }));
    EXPECT_TRUE(refused([](auto& s) { s.keyLights[0].directionCamera = {0, 0, 0}; }));
    EXPECT_TRUE(refused([](auto& s) { s.environment.intensity = -1; }));
    // An image whose sums would not fit is refused before anything is allocated.
    auto huge = renderCinematic(scene, sized(5000), CinematicSettings{});
    ASSERT_FALSE(huge);
    EXPECT_EQ(huge.error().code, ErrorCode::InvalidArgument);
}

TEST(CinematicEnvironment, ReadsPfmAndRefusesBadOnes) {
    const test::TempDir dir;
    const auto good = dir / "env.pfm";
    {
        std::ofstream out(good, std::ios::binary);
        out << "PF\n2 1\n-1.0\n";
        const float px[6] = {0.5f, 1.0f, 2.0f, 3.0f, 0.0f, 0.25f};
        out.write(reinterpret_cast<const char*>(px), sizeof px);
    }
    auto env = loadEnvironmentPfm(good);
    ASSERT_TRUE(env) << env.error().message;
    EXPECT_EQ(env->width, 2);
    EXPECT_EQ(env->height, 1);
    EXPECT_EQ(env->rgb[2], 2.0f);
    EXPECT_EQ(env->rgb[3], 3.0f);
    const auto cut = dir / "cut.pfm";
    {
        std::ofstream out(cut, std::ios::binary);
        out << "PF\n4 4\n-1.0\n" << std::string(20, '\0');
    }
    auto r = loadEnvironmentPfm(cut);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::Truncated);
    EXPECT_NE(r.error().message.find("cut.pfm"), std::string::npos);
    const auto huge = dir / "huge.pfm";
    std::ofstream(huge) << "PF\n100000 100000\n-1.0\n";
    EXPECT_FALSE(loadEnvironmentPfm(huge));
    EXPECT_FALSE(loadEnvironmentPfm(dir / "missing.pfm"));
}

}  // namespace
}  // namespace lucent::cinematic

namespace lucent::cinematic {
namespace {

double rmse(const std::vector<float>& a, const std::vector<float>& b) {
    double sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += (double(a[i]) - b[i]) * (a[i] - b[i]);
    return std::sqrt(sum / double(a.size()));
}

// The image's linear colour back from the 8-bit output would lose too much: compare the tone
// mapped bytes instead (what a user sees), over the pixels the ball covers.
double byteRmse(const render::Image& a, const render::Image& b) {
    double sum = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) {
        if (i % 4 == 3)
            continue;
        const double d = double(a.rgba[i]) - double(b.rgba[i]);
        sum += d * d;
    }
    return std::sqrt(sum / double(a.rgba.size() * 3 / 4));
}

TEST(CinematicNoiseFilter, BringsAFewSamplesCloserToTheConvergedImage) {
    render::Scene scene = sceneFor(ballVolume(false), 0.3);
    CinematicSettings s;
    s.samplesPerPixel = 4;
    auto noisy = renderCinematic(scene, sized(48), s);
    s.filterNoise = true;
    auto filtered = renderCinematic(scene, sized(48), s);
    s.filterNoise = false;
    s.samplesPerPixel = 512;
    s.seed = 99;
    auto converged = renderCinematic(scene, sized(48), s);
    ASSERT_TRUE(noisy && filtered && converged);
    // The filter only changes the picture, never the estimates it reports.
    EXPECT_EQ(rmse(noisy->radiance, filtered->radiance), 0.0);
    const double before = byteRmse(noisy->image, converged->image);
    const double after = byteRmse(filtered->image, converged->image);
    EXPECT_LT(after, 0.75 * before) << before << " -> " << after;  // measured: 10.9 -> 7.0
    // The silhouette stays where it was: coverage is not filtered.
    EXPECT_EQ(noisy->coverage, filtered->coverage);
}

}  // namespace
}  // namespace lucent::cinematic

namespace lucent::cinematic {
namespace {

TEST(CinematicToneMap, IsMonotonicFromBlackToWhite) {
    EXPECT_EQ(toneMap({0, 0, 0}, 1.0), (std::array<std::uint8_t, 3>{0, 0, 0}));
    EXPECT_EQ(toneMap({1000, 1000, 1000}, 1.0), (std::array<std::uint8_t, 3>{255, 255, 255}));
    int previous = -1;
    for (float x = 0; x < 20; x += 0.01f) {
        const int v = toneMap({x, x, x}, 1.0)[0];
        ASSERT_GE(v, previous) << x;
        previous = v;
    }
    // Exposure scales the radiance before the curve.
    EXPECT_EQ(toneMap({0.5f, 0.5f, 0.5f}, 2.0), toneMap({1, 1, 1}, 1.0));
}

}  // namespace
}  // namespace lucent::cinematic

namespace lucent::cinematic {
namespace {

TEST(CinematicRender, NanVoxelsRenderWithoutHarm) {
    // A float volume with NaN holes (as some NIfTI files have): the NaNs read as the lowest
    // table entry; nothing crashes, every pixel stays finite.
    VolumeGeometry g;
    g.dims = {16, 16, 16};
    auto v = Volume::create(g, VoxelType::Float32);
    ASSERT_TRUE(v);
    for (int k = 0; k < 16; ++k)
        for (int j = 0; j < 16; ++j)
            for (int i = 0; i < 16; ++i)
                v->setValue(i, j, k, (i + j + k) % 5 == 0 ? std::nan("") : double(i * 10));
    auto volume = std::make_shared<const Volume>(std::move(*v));
    render::Scene scene = sceneFor(volume, 0.5);
    CinematicSettings s;
    s.samplesPerPixel = 2;
    auto r = renderCinematic(scene, sized(16), s);
    ASSERT_TRUE(r) << r.error().message;
    for (float x : r->radiance) ASSERT_TRUE(std::isfinite(x));
}

}  // namespace
}  // namespace lucent::cinematic
