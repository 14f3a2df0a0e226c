// The sampling routines against their densities: the Henyey-Greenstein mean cosine (-g in
// Lucent's convention, wo pointing back along the ray) and normalisation, cone and hemisphere.
#include "cinematic/scattering.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lucent::cinematic {
namespace {

TEST(CinematicScattering, HenyeyGreensteinSamplesHaveMeanCosineMinusG) {
    const Vec3d wo = normalize(Vec3d{0.3, -0.4, 0.8});
    for (double g : {-0.7, -0.2, 0.0, 0.4, 0.85}) {
        PathRandom rng(1, 2, 3);
        const int n = 200000;
        double sum = 0;
        for (int i = 0; i < n; ++i) {
            const Vec3d wi = sampleHenyeyGreenstein(wo, g, rng);
            ASSERT_NEAR(length(wi), 1.0, 1e-9);
            sum += dot(wo, wi);
        }
        // Forward scattering (g > 0) keeps the light going: wi close to -wo.
        EXPECT_NEAR(sum / n, -g, 0.006) << "g " << g;
    }
}

TEST(CinematicScattering, HenyeyGreensteinIntegratesToOne) {
    for (double g : {-0.5, 0.0, 0.3, 0.9}) {
        // Integral over the sphere of p(cos) = 2 pi * integral over cos in [-1, 1].
        double sum = 0;
        const int n = 200000;
        for (int i = 0; i < n; ++i) {
            const double c = -1 + (i + 0.5) * 2.0 / n;
            sum += henyeyGreenstein(c, g) * 2.0 / n;
        }
        EXPECT_NEAR(2 * kPi * sum, 1.0, 1e-4) << "g " << g;
    }
}

TEST(CinematicScattering, ConeAndHemisphereStayInsideTheirDomain) {
    const Vec3d axis = normalize(Vec3d{-1, 2, 0.5});
    PathRandom rng(5, 6, 7);
    const double cosMax = std::cos(5 * kPi / 180);
    double cosSum = 0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        EXPECT_GE(dot(uniformCone(axis, cosMax, rng), axis), cosMax - 1e-12);
        const Vec3d h = cosineHemisphere(axis, rng);
        EXPECT_GE(dot(h, axis), -1e-12);
        cosSum += dot(h, axis);
    }
    // Cosine-weighted: E[cos] = 2/3.
    EXPECT_NEAR(cosSum / n, 2.0 / 3.0, 0.005);
}

TEST(CinematicScattering, RandomStreamsDependOnlyOnTheirKey) {
    PathRandom a(9, 1234, 5), b(9, 1234, 5), c(9, 1235, 5), d(10, 1234, 5);
    const double first = a.uniform();
    EXPECT_EQ(first, b.uniform());
    EXPECT_NE(first, c.uniform());
    EXPECT_NE(first, d.uniform());
    double mean = 0;
    for (int i = 0; i < 100000; ++i) {
        const double u = a.uniform();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        mean += u;
    }
    EXPECT_NEAR(mean / 100000, 0.5, 0.005);
}

}  // namespace
}  // namespace lucent::cinematic
