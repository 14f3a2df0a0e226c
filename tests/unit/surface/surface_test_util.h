// Analytic volumes for the surface tests.
#pragma once

#include <lucent/core/math.h>
#include <lucent/volume/volume.h>

#include <cmath>
#include <cstdint>
#include <functional>

namespace lucent::test {

// A rotation (non-identity direction) about a tilted axis.
inline Mat3 tiltedRotation() {
    const double a = 0.5, b = 0.3;
    const Mat3 rz =
        Mat3::fromColumns({std::cos(a), std::sin(a), 0}, {-std::sin(a), std::cos(a), 0}, {0, 0, 1});
    const Mat3 rx =
        Mat3::fromColumns({1, 0, 0}, {0, std::cos(b), std::sin(b)}, {0, -std::sin(b), std::cos(b)});
    return rz * rx;
}

// Float volume whose value at each voxel is f(world position of its centre).
inline Volume fieldVolume(const VolumeGeometry& g, const std::function<double(const Vec3d&)>& f) {
    Volume v = Volume::create(g, VoxelType::Float32).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k) {
        for (std::int64_t j = 0; j < g.dims.y; ++j) {
            for (std::int64_t i = 0; i < g.dims.x; ++i) {
                v.setValue(i, j, k, f(w.apply({double(i), double(j), double(k)})));
            }
        }
    }
    return v;
}

// value = radius - distance to the centre of the grid (mm): the iso-0 surface is the sphere.
inline Volume sphereVolume(const VolumeGeometry& g, double radiusMm, Vec3d* centreOut = nullptr) {
    const Vec3d centre = g.worldFromIndex().apply(
        {double(g.dims.x - 1) / 2, double(g.dims.y - 1) / 2, double(g.dims.z - 1) / 2});
    if (centreOut)
        *centreOut = centre;
    return fieldVolume(g, [&](const Vec3d& p) { return radiusMm - length(p - centre); });
}

}  // namespace lucent::test
