// Denoising against known answers: a median removes an impulse and keeps a step exactly; the
// bilateral filter and diffusion lower speckle-like noise while a strong edge keeps its
// contrast; diffusion conserves the mean; results do not depend on the thread count.
#include <gtest/gtest.h>
#include <lucent/volume/denoise.h>

#include <cmath>
#include <random>

namespace lucent {
namespace {

Volume floatVolume(int n) {
    VolumeGeometry g;
    g.dims = {n, n, n};
    auto v = Volume::create(g, VoxelType::Float32);
    EXPECT_TRUE(v);
    return std::move(*v);
}

// A step from 20 to 100 at x = n/2 plus Gaussian noise: log-compressed B-mode speckle is
// roughly additive.
Volume noisyStep(int n, double noise) {
    Volume v = floatVolume(n);
    std::mt19937 rng(7);
    std::normal_distribution<double> gauss(0, noise);
    for (int k = 0; k < n; ++k) {
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) v.setValue(i, j, k, (i < n / 2 ? 20 : 100) + gauss(rng));
        }
    }
    return v;
}

// Standard deviation over the flat bright half (away from the edge).
double flatStd(const Volume& v) {
    const int n = int(v.dims().x);
    double s = 0, s2 = 0, count = 0;
    for (int k = 2; k < n - 2; ++k) {
        for (int j = 2; j < n - 2; ++j) {
            for (int i = n / 2 + 3; i < n - 2; ++i) {
                const double x = v.value(i, j, k);
                s += x, s2 += x * x, count += 1;
            }
        }
    }
    return std::sqrt(s2 / count - (s / count) * (s / count));
}

// Mean bright side minus mean dark side, one voxel either side of the edge.
double edgeContrast(const Volume& v) {
    const int n = int(v.dims().x);
    double lo = 0, hi = 0;
    for (int k = 0; k < n; ++k) {
        for (int j = 0; j < n; ++j) {
            lo += v.value(n / 2 - 1, j, k);
            hi += v.value(n / 2, j, k);
        }
    }
    return (hi - lo) / double(n * n);
}

Volume run(const Volume& v, DenoiseMethod m, int threads = 0) {
    DenoiseOptions o;
    o.method = m;
    o.threads = threads;
    auto out = denoise(v, o);
    EXPECT_TRUE(out) << out.error().message;
    return std::move(*out);
}

TEST(Denoise, MedianRemovesAnImpulseAndKeepsAStep) {
    Volume v = floatVolume(9);
    for (int k = 0; k < 9; ++k) {
        for (int j = 0; j < 9; ++j) {
            for (int i = 0; i < 9; ++i) v.setValue(i, j, k, i < 4 ? 10 : 50);
        }
    }
    v.setValue(6, 4, 4, 255);
    const Volume out = run(v, DenoiseMethod::Median);
    for (int k = 0; k < 9; ++k) {
        for (int j = 0; j < 9; ++j) {
            for (int i = 0; i < 9; ++i)
                ASSERT_EQ(out.value(i, j, k), i < 4 ? 10 : 50) << i << j << k;
        }
    }
}

TEST(Denoise, BilateralAndDiffusionLowerNoiseAndKeepTheEdge) {
    const Volume v = noisyStep(24, 12);
    const double noise = flatStd(v), contrast = edgeContrast(v);
    for (DenoiseMethod m :
         {DenoiseMethod::Bilateral, DenoiseMethod::Diffusion, DenoiseMethod::Median}) {
        const Volume out = run(v, m);
        EXPECT_LT(flatStd(out), 0.5 * noise) << toString(m);
        EXPECT_GT(edgeContrast(out), 0.8 * contrast) << toString(m);
    }
}

TEST(Denoise, DiffusionConservesTheMean) {
    const Volume v = noisyStep(16, 15);
    const Volume out = run(v, DenoiseMethod::Diffusion);
    double a = 0, b = 0;
    for (std::int64_t i = 0; i < v.voxelCount(); ++i) {
        a += double(v.voxels<float>()[std::size_t(i)]);
        b += double(out.voxels<float>()[std::size_t(i)]);
    }
    EXPECT_NEAR(b / a, 1, 1e-5);
}

TEST(Denoise, TheThreadCountDoesNotChangeTheResult) {
    const Volume v = noisyStep(16, 15);
    for (DenoiseMethod m :
         {DenoiseMethod::Median, DenoiseMethod::Bilateral, DenoiseMethod::Diffusion}) {
        const Volume one = run(v, m, 1), two = run(v, m, 2);
        EXPECT_TRUE(std::ranges::equal(one.bytes(), two.bytes())) << toString(m);
    }
}

TEST(Denoise, RefusesABadStrengthAndNamesTheMethods) {
    const Volume v = floatVolume(4);
    for (double s : {0.0, -1.0, 11.0, std::nan("")}) {
        DenoiseOptions o;
        o.strength = s;
        EXPECT_FALSE(denoise(v, o)) << s;
    }
    EXPECT_EQ(denoiseMethodFromString("bilateral"), DenoiseMethod::Bilateral);
    EXPECT_FALSE(denoiseMethodFromString("gaussian"));
}

}  // namespace
}  // namespace lucent
