// What a render of a volume holds in memory besides the volume, for `lucent info` and the
// renderer's own choice of layout: the bricked copy the SIMD kernels read (16-bit volumes,
// when memory allows it), the min/max grid of empty-space skipping and the smoothed copy the
// gradient is taken from when Appearance::gradientSmoothingMm is set.
#pragma once

#include <lucent/volume/volume.h>

#include <cstdint>

namespace lucent::render {

struct RenderMemory {
    std::uint64_t volumeBytes = 0;
    std::uint64_t bricksBytes = 0;    // 0: no bricked copy (see bricked)
    std::uint64_t gridBytes = 0;      // the min/max grid
    std::uint64_t smoothedBytes = 0;  // 0: no smoothed gradient
    // Whether the bricked copy is made; when not, why not (for a message).
    bool bricked = false;
    const char* noBricksReason = "";
    std::uint64_t total() const { return volumeBytes + bricksBytes + gridBytes + smoothedBytes; }
};

// The memory a render of `volume` needs, with the bricked copy when `availableBytes` (the
// memory still free with the volume loaded, availableMemoryBytes()) holds it and some room
// for the rest; gradientSmoothingMm 0: no smoothed copy.
RenderMemory renderMemory(const Volume& volume,
                          double gradientSmoothingMm,
                          std::uint64_t availableBytes);

}  // namespace lucent::render
