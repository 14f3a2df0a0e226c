// Synthetic label maps and anatomies in unrelated grids, for the segment tests.
#pragma once

#include <lucent/volume/volume.h>

#include <cmath>

namespace lucent::test {

// A grid rotated by `degrees` about the axis (1, 1, 1)/sqrt(3), with the given spacing, whose
// voxel centres cover a cube of `halfWidthMm` around `centreMm`.
inline VolumeGeometry rotatedGrid(const Vec3d& centreMm,
                                  double halfWidthMm,
                                  const Vec3d& spacingMm,
                                  double degrees) {
    const double a = degrees * M_PI / 180.0;
    const Vec3d u = normalize(Vec3d{1, 1, 1});
    const double c = std::cos(a), s = std::sin(a), t = 1 - c;
    Mat3 r;  // Rodrigues' rotation
    r.m = {{{t * u.x * u.x + c, t * u.x * u.y - s * u.z, t * u.x * u.z + s * u.y},
            {t * u.x * u.y + s * u.z, t * u.y * u.y + c, t * u.y * u.z - s * u.x},
            {t * u.x * u.z - s * u.y, t * u.y * u.z + s * u.x, t * u.z * u.z + c}}};
    VolumeGeometry g;
    g.spacingMm = spacingMm;
    g.direction = r;
    for (int axis = 0; axis < 3; ++axis) {
        g.dims[axis] = static_cast<std::int64_t>(std::ceil(2 * halfWidthMm / spacingMm[axis])) + 1;
    }
    const Vec3d halfIndex = {double(g.dims.x - 1) / 2, double(g.dims.y - 1) / 2,
                             double(g.dims.z - 1) / 2};
    g.originMm = centreMm - r * cwiseMul(spacingMm, halfIndex);
    return g;
}

// Label `label` inside a ball of radius `radiusMm` around `centreMm`, 0 elsewhere.
inline Volume ballLabels(const VolumeGeometry& geometry,
                         const Vec3d& centreMm,
                         double radiusMm,
                         int label) {
    Volume v = Volume::create(geometry, VoxelType::UInt16).value();
    const Affine3 w = geometry.worldFromIndex();
    const auto& d = geometry.dims;
    for (std::int64_t k = 0; k < d.z; ++k)
        for (std::int64_t j = 0; j < d.y; ++j)
            for (std::int64_t i = 0; i < d.x; ++i) {
                const Vec3d p = w.apply({double(i), double(j), double(k)});
                if (length(p - centreMm) <= radiusMm)
                    v.setValue(i, j, k, label);
            }
    return v;
}

}  // namespace lucent::test
