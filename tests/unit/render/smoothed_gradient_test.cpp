// The smoothed gradient (Appearance::gradientSmoothingMm): on a sphere buried in speckle-like
// noise the renderer's gradient (RayMarch::gradientWorld, the scalar kernels, float and
// double) points along the analytic normal far better with smoothing than without; the SIMD
// and scalar kernels still agree with it on; the Renderer's cached copy gives renderImage's
// bytes; a sigma wider than the limit is narrowed, one out of range refused.
#include <gtest/gtest.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/transfer/presets.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "render/classifiers.h"
#include "render/smoothed_volume.h"
#include "unit/render/render_test_util.h"

#define LUCENT_ISA portable
#define LUCENT_ISA_AVX2 0
#include "render/ray_march.h"

namespace lucent::render {
namespace {

constexpr double kRadius = 14;
const Vec3d kCentre{24, 24, 24};

// A 48^3 int16 sphere (inside 1000, outside 300, a 1 mm soft edge) under multiplicative
// Rayleigh speckle (mean 1) and additive Gaussian noise: a B-mode-like texture.
std::shared_ptr<const Volume> speckledSphere(std::uint32_t seed) {
    VolumeGeometry g;
    g.dims = {48, 48, 48};
    auto v = Volume::create(g, VoxelType::Int16).value();
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(1e-9, 1.0);
    std::normal_distribution<double> add(0.0, 80.0);
    for (std::int64_t k = 0; k < 48; ++k) {
        for (std::int64_t j = 0; j < 48; ++j) {
            for (std::int64_t i = 0; i < 48; ++i) {
                const double r = length(toDouble(Vec3i{i, j, k}) - kCentre);
                const double clean = 300 + 700 / (1 + std::exp(r - kRadius));
                // Rayleigh with mean 1: sigma = sqrt(2 / pi).
                const double speckle = std::sqrt(-2 * std::log(u(rng))) * std::sqrt(2 / M_PI);
                v.setValue(i, j, k, std::clamp(clean * speckle + add(rng), -32000.0, 32000.0));
            }
        }
    }
    return std::make_shared<const Volume>(std::move(v));
}

// Mean angle (degrees) between -gradient and the outward normal at points on the sphere.
template <class Real>
double meanAngleDeg(const Volume& v, double sigmaMm) {
    std::shared_ptr<const SmoothedVolume> smoothed;
    Prepared prep;
    prep.dims = v.dims();
    prep.gradientWorldFromIndex = v.worldFromIndex().linear.inverse().transposed();
    prep.simd = false;
    if (sigmaMm > 0) {
        smoothed = SmoothedVolume::build(v, sigmaMm, 0).value();
        prep.smoothed = smoothed->data();
    }
    const transfer::Appearance app;
    const ExactClassifier cls{&app, 1.0};
    const auto* data = reinterpret_cast<const std::int16_t*>(v.bytes().data());
    const portable::RayMarch<Real, std::int16_t, ExactClassifier> march(prep, data, cls);
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, 1.0);
    double sum = 0;
    const int count = 400;
    for (int s = 0; s < count; ++s) {
        const Vec3d dir = normalize(Vec3d{n(rng), n(rng), n(rng)});
        const Vec3d p = kCentre + dir * kRadius;
        const auto g = march.gradientWorld({Real(p.x), Real(p.y), Real(p.z)});
        const Vec3d gd{double(g.x), double(g.y), double(g.z)};
        const double c = std::clamp(-dot(normalize(gd), dir), -1.0, 1.0);
        sum += std::acos(c) * 180 / M_PI;
    }
    return sum / count;
}

TEST(SmoothedGradient, FollowsTheSphereNormalThroughSpeckle) {
    const auto v = speckledSphere(15);
    const double rawF = meanAngleDeg<float>(*v, 0), smoothF = meanAngleDeg<float>(*v, 1.5);
    const double rawD = meanAngleDeg<double>(*v, 0), smoothD = meanAngleDeg<double>(*v, 1.5);
    EXPECT_GT(rawF, 25) << "the noise should make the plain gradient unreliable";
    EXPECT_LT(smoothF, 8);
    EXPECT_LT(smoothF, 0.25 * rawF) << rawF << " vs " << smoothF;
    EXPECT_LT(smoothD, 0.25 * rawD) << rawD << " vs " << smoothD;
    EXPECT_NEAR(smoothF, smoothD, 0.5);
}

TEST(SmoothedGradient, ANoiseFreeFieldKeepsItsDirection) {
    // A linear ramp stays a ramp under a normalised Gaussian (away from the faces).
    VolumeGeometry g;
    g.dims = {32, 32, 32};
    g.spacingMm = {0.5, 1.0, 2.0};
    const auto v = testutil::makeVolume(g, [](const Vec3d& p) { return 3 * p.x - 2 * p.y + p.z; });
    const auto s = SmoothedVolume::build(*v, 1.0, 0).value();
    const auto* f = reinterpret_cast<const float*>(v->bytes().data());
    const std::int64_t at = 16 + 32 * (16 + 32 * 16);
    EXPECT_NEAR(s->data()[at], f[at], 1e-3);
}

TEST(SmoothedGradient, AnImpulseBecomesTheSeparableGaussian) {
    // sigma 1 mm on spacing (1, 0.5, 2) mm: 1, 2 and 0.5 voxels along x, y, z.
    VolumeGeometry g;
    g.dims = {21, 21, 21};
    g.spacingMm = {1, 0.5, 2};
    auto v = Volume::create(g, VoxelType::UInt16).value();
    v.setValue(10, 10, 10, 1000);
    const auto s = SmoothedVolume::build(v, 1.0, 0).value();
    const auto taps = [](double sigma, int d) {
        const int r = int(std::ceil(3 * sigma));
        double sum = 0;
        for (int k = -r; k <= r; ++k) sum += std::exp(-0.5 * k * k / (sigma * sigma));
        return std::abs(d) > r ? 0.0 : std::exp(-0.5 * d * d / (sigma * sigma)) / sum;
    };
    for (int dz = -3; dz <= 3; ++dz) {
        for (int dy = -7; dy <= 7; ++dy) {
            for (int dx = -4; dx <= 4; ++dx) {
                const double want = 1000 * taps(1, dx) * taps(2, dy) * taps(0.5, dz);
                const float got = s->data()[(10 + dx) + 21 * ((10 + dy) + 21 * (10 + dz))];
                EXPECT_NEAR(got, want, 1e-3 + 1e-5 * want) << dx << "," << dy << "," << dz;
            }
        }
    }
}

Scene sphereScene(std::shared_ptr<const Volume> v, double sigmaMm) {
    RenderOptions o;
    o.preset = "us-soft-tissue";
    o.width = o.height = 96;
    o.view = StandardView::Left;
    o.azimuthDeg = 20;
    o.elevationDeg = 15;
    o.gradientSmoothingMm = sigmaMm;
    return buildScene(std::move(v), o).value().scene;
}

RenderParams params(bool simd) {
    RenderParams p;
    p.width = p.height = 96;
    p.simd = simd;
    return p;
}

TEST(SmoothedGradient, SimdAndScalarKernelsAgree) {
    const auto v = speckledSphere(3);
    const Scene scene = sphereScene(v, 1.2);
    const auto simd = renderImage(scene, params(true)).value();
    const auto scalar = renderImage(scene, params(false)).value();
    int worst = 0;
    for (std::size_t i = 0; i < simd.image.rgba.size(); ++i)
        worst = std::max(worst, std::abs(int(simd.image.rgba[i]) - int(scalar.image.rgba[i])));
    EXPECT_LE(worst, 2);
    // With gradient opacity (the smoothed magnitude weighs the opacity) as well.
    Scene withOpacity = scene;
    withOpacity.appearance.gradientOpacity.addPoint(0, 0.2);
    withOpacity.appearance.gradientOpacity.addPoint(60, 1);
    const auto simdG = renderImage(withOpacity, params(true)).value();
    const auto scalarG = renderImage(withOpacity, params(false)).value();
    int worstG = 0;
    for (std::size_t i = 0; i < simdG.image.rgba.size(); ++i)
        worstG = std::max(worstG, std::abs(int(simdG.image.rgba[i]) - int(scalarG.image.rgba[i])));
    EXPECT_LE(worstG, 2);
    EXPECT_NE(simdG.image.rgba, simd.image.rgba);
    // Smoothing changes the picture.
    const auto plain = renderImage(sphereScene(v, 0), params(true)).value();
    EXPECT_NE(plain.image.rgba, simd.image.rgba);
}

TEST(SmoothedGradient, TheRenderersCacheFollowsTheSigma) {
    const auto v = speckledSphere(4);
    Renderer r;
    for (double sigma : {1.0, 0.0, 2.0, 2.0, 1.0}) {
        const Scene scene = sphereScene(v, sigma);
        const auto cached = r.render(scene, params(true)).value();
        const auto fresh = renderImage(scene, params(true)).value();
        EXPECT_EQ(cached.image.rgba, fresh.image.rgba) << sigma;
    }
}

TEST(SmoothedGradient, AWideSigmaIsNarrowedAndOutOfRangeIsRefused) {
    // 5 mm on a 0.1 mm grid is 50 voxels: narrowed to kMaxSigmaVoxels (the same copy as 1.2 mm).
    VolumeGeometry g;
    g.dims = {40, 6, 6};
    g.spacingMm = {0.1, 0.1, 0.1};
    const auto v = testutil::makeVolume(g, [](const Vec3d& p) { return p.x > 2 ? 1.0 : 0.0; });
    const auto wide = SmoothedVolume::build(*v, 5.0, 0).value();
    const auto limit = SmoothedVolume::build(*v, SmoothedVolume::kMaxSigmaVoxels * 0.1, 0).value();
    for (std::int64_t i = 0; i < 40 * 36; ++i) EXPECT_EQ(wide->data()[i], limit->data()[i]) << i;
    // The copy's memory bound: 40 * 6 * 6 floats are 5760 bytes.
    const auto big = SmoothedVolume::build(*v, 1.0, 0, 5000);
    ASSERT_FALSE(big);
    EXPECT_EQ(big.error().code, ErrorCode::TooLarge);
    EXPECT_NE(big.error().message.find("MiB"), std::string::npos) << big.error().message;
    for (double bad : {-1.0, std::nan(""), 1e9}) {
        Scene scene = sphereScene(speckledSphere(1), 1);
        scene.appearance.gradientSmoothingMm = bad;
        EXPECT_FALSE(renderImage(scene, params(true))) << bad;
        EXPECT_FALSE(SmoothedVolume::build(*v, bad, 0)) << bad;
        RenderOptions o;
        o.gradientSmoothingMm = bad;
        EXPECT_FALSE(buildScene(v, o)) << bad;
    }
}

}  // namespace
}  // namespace lucent::render
