// Private to the ultrasound module: filling the voxels no frame reached.
#pragma once

#include <lucent/ultrasound/reconstruction.h>

#include <cstdint>
#include <vector>

namespace lucent::ultrasound {

Result<void> checkHoleFillingElement(const HoleFillingElement& element);

// Fills unknown voxels from the known ones around them (each hole from the first element that
// can fill it, reading only voxels known before filling, so the result does not depend on the
// order of work). Marks the filled ones known; returns how many were filled.
std::int64_t fillHoles(const Vec3i& dims,
                       std::vector<float>& values,
                       std::vector<std::uint8_t>& known,
                       const std::vector<float>& accumulated,
                       const std::vector<HoleFillingElement>& elements,
                       int threads);

}  // namespace lucent::ultrasound
