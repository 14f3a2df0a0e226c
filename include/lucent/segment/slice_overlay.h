// Segmentations on slices: the label at each pixel of a resliced image (nearest label-map
// voxel, so labels never blend into each other), and the labels drawn over the grey image,
// filled at an opacity and/or outlined.
#pragma once

#include <lucent/mpr/reslice.h>
#include <lucent/segment/color_table.h>
#include <lucent/segment/label_map.h>

#include <cstdint>
#include <span>
#include <vector>

namespace lucent::segment {

// Labels at the pixel centres of a planar slice: width * height, rows top to bottom.
std::vector<std::uint16_t> sliceLabels(const LabelMap& labels,
                                       const mpr::SliceGeometry& geometry,
                                       int width,
                                       int height,
                                       int threads = 0);

struct SliceOverlayOptions {
    float opacity = 0.5f;    // fill opacity, times each label's own opacity (0 = outline only)
    bool outline = false;    // draw each label's boundary pixels in its full colour
    std::vector<int> shown;  // labels to draw; empty = every label the table does not hide
};

// Draws the shown labels over `rgb` (3 bytes per pixel, width * height), in place.
void drawLabels(std::span<std::uint8_t> rgb,
                int width,
                int height,
                std::span<const std::uint16_t> labels,
                const ColorTable& table,
                const SliceOverlayOptions& options);

// Grey to RGB, the canvas the layers are drawn on.
std::vector<std::uint8_t> grayToRgb(std::span<const std::uint8_t> gray);

}  // namespace lucent::segment
