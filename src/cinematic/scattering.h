// What happens at a collision: Henyey-Greenstein volume scattering, or a surface-like lobe
// (Lambert + normalised Blinn-Phong) on the gradient's normal. Directions are unit world
// vectors; wo points back along the incoming ray, wi towards where the light comes from.
#pragma once

#include <lucent/core/math.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "random.h"

namespace lucent::cinematic {

inline constexpr double kPi = std::numbers::pi;

// Any unit vector n extended to a right-handed orthonormal frame (t, b, n).
inline void frameAround(const Vec3d& n, Vec3d& t, Vec3d& b) {
    const Vec3d a = std::abs(n.x) < 0.9 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
    t = normalize(cross(a, n));
    b = cross(n, t);
}

inline Vec3d fromFrame(const Vec3d& n, double x, double y, double z) {
    Vec3d t, b;
    frameAround(n, t, b);
    return t * x + b * y + n * z;
}

inline Vec3d uniformSphere(PathRandom& rng) {
    const double z = 1 - 2 * rng.uniform();
    const double r = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * kPi * rng.uniform();
    return {r * std::cos(phi), r * std::sin(phi), z};
}

// Cosine-weighted direction about n; pdf cos(theta) / pi.
inline Vec3d cosineHemisphere(const Vec3d& n, PathRandom& rng) {
    const double u = rng.uniform(), phi = 2 * kPi * rng.uniform();
    const double r = std::sqrt(u);
    return fromFrame(n, r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1 - u)));
}

// A direction uniformly inside the cone of half-angle acos(cosMax) about axis.
inline Vec3d uniformCone(const Vec3d& axis, double cosMax, PathRandom& rng) {
    const double z = 1 - rng.uniform() * (1 - cosMax);
    const double r = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * kPi * rng.uniform();
    return fromFrame(axis, r * std::cos(phi), r * std::sin(phi), z);
}

// Henyey-Greenstein phase function of the angle between wo and wi (per steradian), g > 0
// scattering forward (wi near -wo... i.e. light continuing along the ray).
inline double henyeyGreenstein(double cosTheta, double g) {
    const double d = 1 + g * g + 2 * g * cosTheta;
    return (1 - g * g) / (4 * kPi * d * std::sqrt(d));
}

// Samples wi from the phase function exactly (the weight phase / pdf is 1). cosTheta is
// between wo and wi, so forward scattering (g > 0) gives wi close to -wo.
inline Vec3d sampleHenyeyGreenstein(const Vec3d& wo, double g, PathRandom& rng) {
    const double u = rng.uniform();
    double cosTheta;
    if (std::abs(g) < 1e-3) {
        cosTheta = 1 - 2 * u;
    } else {
        const double s = (1 - g * g) / (1 + g - 2 * g * u);
        cosTheta = -(1 + g * g - s * s) / (2 * g);
    }
    cosTheta = std::clamp(cosTheta, -1.0, 1.0);
    const double sinTheta = std::sqrt(std::max(0.0, 1 - cosTheta * cosTheta));
    const double phi = 2 * kPi * rng.uniform();
    return fromFrame(wo, sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta);
}

// The surface lobe's BRDF (without the albedo of the diffuse part, which the caller applies):
// returns the diffuse and the specular factor separately.
struct SurfaceLobe {
    double diffuse = 0.9;   // weight of albedo / pi
    double specular = 0.1;  // weight of the normalised Blinn-Phong lobe
    double power = 20;

    void evaluate(const Vec3d& n,
                  const Vec3d& wo,
                  const Vec3d& wi,
                  double& diffuseOut,
                  double& specularOut) const {
        const double cosI = dot(n, wi);
        if (!(cosI > 0) || !(dot(n, wo) > 0)) {
            diffuseOut = specularOut = 0;
            return;
        }
        diffuseOut = diffuse / kPi;
        const Vec3d h = normalize(wo + wi);
        specularOut =
            specular * (power + 8) / (8 * kPi) * std::pow(std::max(0.0, dot(n, h)), power);
    }
};

}  // namespace lucent::cinematic
