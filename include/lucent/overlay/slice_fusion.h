// A second volume fused on a slice of the first: resampled (linear, in world space) at the
// slice's pixel centres, coloured by its own map and range, blended over the slice.
#pragma once

#include <lucent/mpr/reslice.h>
#include <lucent/overlay/colormap.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <span>
#include <vector>

namespace lucent::overlay {

// The overlay's values at the pixel centres of `geometry` (planar), NaN where the pixel is
// outside the overlay's voxel box. width * height, rows top to bottom.
Result<std::vector<float>> resampleOnSlice(const Volume& overlay,
                                           const mpr::SliceGeometry& geometry,
                                           int width,
                                           int height,
                                           int threads = 0);

// Blends the classified values over `rgb` (3 bytes per pixel), in place.
void blendOverSlice(std::span<std::uint8_t> rgb,
                    std::span<const float> values,
                    const OverlayStyle& style);

}  // namespace lucent::overlay
