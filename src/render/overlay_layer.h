// Private to the render module: a frame's fused overlay (Scene::overlay) prepared for the
// composite kernel: its values as floats, the map from the anatomy's index space to its own,
// its classification baked into a table, which of its bricks hold visible values, and the
// anatomy's skipping masks with the bricks the overlay shows through kept.
#pragma once

#include <lucent/overlay/colormap.h>
#include <lucent/render/scene.h>
#include <lucent/volume/min_max_grid.h>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "render/prepared.h"

namespace lucent::render {

struct AppearanceTables;

struct OverlayPrepared {
    std::vector<float> copy;        // the voxels as floats (empty when they already are)
    const float* values = nullptr;  // dims.x * dims.y * dims.z, i fastest
    Vec3i dims;
    double overlayFromIndex[3][4] = {};  // anatomy index -> overlay index (affine, row-major)

    overlay::OverlayStyle style;
    bool twoSided = false;
    double opacityExponent = 1;  // step / the appearance's reference step
    // Float renders: colour (linear) and step-corrected opacity at t = i / kTable of the range,
    // the positive side then (two-sided) the negative side, each with a guard entry.
    static constexpr int kTable = 1024;
    std::vector<std::array<float, 4>> table;

    // Bricks of kBrick voxels (one voxel of overlap, as MinMaxGrid's): 1 where a sample may
    // be visible. visibleLower/Upper bound those bricks in overlay index space. Small, so
    // that the anatomy's empty bricks they keep from being skipped stay close to the visible
    // values: on the MNI template with the SPM map, 8-voxel bricks kept 32 % more samples than
    // the plain frame, 4-voxel ones 13 %, 2-voxel ones 6 % (docs/PERFORMANCE.md).
    static constexpr int kBrick = 2;
    Vec3i nb{0, 0, 0};
    std::vector<std::uint8_t> brickVisible;
    Vec3d visibleLower, visibleUpper;

    // The anatomy's skipping masks (AppearanceTables' brickEmpty / macroEmpty) with every
    // brick that a visible overlay brick reaches kept.
    std::vector<std::uint8_t> brickEmpty, macroEmpty;
};

// Opacity at t in [0, 1] of the range above the threshold, per reference step: it rises
// linearly from 0 at the threshold to the overlay's opacity a quarter of the way up.
inline double overlayOpacityAt(const overlay::OverlayStyle& style, double t) {
    return double(style.opacity) * std::min(1.0, 4.0 * std::max(0.0, t));
}

// The overlay of `scene` for this frame; null when the scene has none, or when it is nowhere
// visible (then the frame is the plain one). prep's transforms, step and tables are set.
std::unique_ptr<OverlayPrepared> prepareOverlay(const Scene& scene,
                                                const Prepared& prep,
                                                const MinMaxGrid* grid,
                                                int threads);

}  // namespace lucent::render
