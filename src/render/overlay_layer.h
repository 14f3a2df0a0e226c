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
    // What it was built from, for Renderer's cache: the overlay and the anatomy (held, so that
    // their addresses name no other volume meanwhile), the style, the step, and the tables
    // and grid whose masks it extends.
    struct Inputs {
        std::shared_ptr<const Volume> overlay, anatomy;
        overlay::OverlayStyle style;
        double stepMm = 0, referenceStepMm = 1;
        std::shared_ptr<const AppearanceTables> tables;
        const MinMaxGrid* grid = nullptr;
        bool reference = false;
        bool operator==(const Inputs& o) const {
            return overlay == o.overlay && anatomy == o.anatomy &&
                   style.colormap == o.style.colormap && style.low == o.style.low &&
                   style.high == o.style.high && style.opacity == o.style.opacity &&
                   stepMm == o.stepMm && referenceStepMm == o.referenceStepMm &&
                   tables == o.tables && grid == o.grid && reference == o.reference;
        }
    } inputs;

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
// cache (may be null): an earlier frame's, reused when built from the same inputs (tables:
// the shared tables prep.tables points to, if kept across frames) and replaced otherwise.
std::shared_ptr<const OverlayPrepared> prepareOverlay(
    const Scene& scene,
    const Prepared& prep,
    const MinMaxGrid* grid,
    int threads,
    const std::shared_ptr<const AppearanceTables>& tables = nullptr,
    std::shared_ptr<const OverlayPrepared>* cache = nullptr);

}  // namespace lucent::render
