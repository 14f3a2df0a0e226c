// Geometry of the text-header formats: spacing, direction and origin from per-axis vectors.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <filesystem>

namespace lucent::io::detail {

// Spacing and unit direction from three axis vectors (columns of direction * diag(spacing)).
// InvalidFormat when an axis vector is zero or not finite, or when the axes are parallel.
Result<void> geometryFromAxes(const Vec3d axes[3],
                              VolumeGeometry& geometry,
                              const std::filesystem::path& path);

}  // namespace lucent::io::detail
