// Exact Euclidean distance transform in millimetres (anisotropic spacing): for every voxel of
// a region, the distance to the nearest voxel outside it. Separable, one pass per axis
// (Felzenszwalb and Huttenlocher's lower envelope of parabolas).
#pragma once

#include <lucent/core/math.h>

#include <cstdint>
#include <span>
#include <vector>

namespace lucent::endoscopy {

// `inside` holds width * height * depth flags (x fastest). Voxels outside get 0; a region
// with no outside voxel gets +infinity. Deterministic for any thread count.
std::vector<float> distanceToOutsideMm(std::span<const std::uint8_t> inside,
                                       const Vec3i& dims,
                                       const Vec3d& spacingMm,
                                       int threads = 0);

}  // namespace lucent::endoscopy
