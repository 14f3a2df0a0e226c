// Private to the cinematic module: the environment's radiance and the filmic curve.
#pragma once

#include <lucent/cinematic/cinematic.h>

#include <array>

namespace lucent::cinematic {

// Radiance arriving from direction dirCamera (unit, camera frame: x right, y up, z towards
// the viewer), intensity applied.
std::array<double, 3> environmentRadiance(const Environment& env, const Vec3d& dirCamera);

// Linear radiance (exposure applied) to linear display values in [0, 1].
std::array<double, 3> filmic(const std::array<double, 3>& linear);

}  // namespace lucent::cinematic
