// Private to the render module: what frames derive from the appearance, the sample distance and
// the volume's brick grid, kept by Renderer while those stay the same so that a moving camera
// does not rebuild them.
#pragma once

#include <lucent/transfer/lookup_table.h>
#include <lucent/volume/min_max_grid.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "render/prepared.h"

namespace lucent::render {

// Which lookup-table entries are (near) visible, for the SIMD visibility filter.
struct VisibilityFlags {
    float lower = 0, invBin = 1, last = 0;
    std::vector<std::int32_t> flags;  // entry i: any opacity > 0 in entries i-2 .. i+3
    // The same as at most kMaxIntervals runs of flagged table positions [lo, hi) (compared
    // instead of gathered); intervalCount = 0 when there are more runs.
    static constexpr int kMaxIntervals = 4;
    int intervalCount = 0;
    float intervalLo[kMaxIntervals] = {}, intervalHi[kMaxIntervals] = {};

    // Fills the intervals from the flags.
    void buildIntervals();
};

// The lookup table, the shading and SIMD filter tables and the skipping masks of a frame.
struct AppearanceTables {
    // The inputs they were built from (besides the volume, which Renderer keeps them for).
    struct Inputs {
        const MinMaxGrid* grid = nullptr;  // null: no skipping
        transfer::Appearance appearance;
        RenderMode mode = RenderMode::Composite;
        std::vector<transfer::IsoSurfaceStyle> isos;
        double stepMm = 0;
        bool reference = false, simd = true;
        bool operator==(const Inputs&) const = default;
    } inputs;

    transfer::BakedLookupTable lut;  // float renders (the reference classifies exactly)

    // ndl^specularPower at ndl = i / kSpecularTableSize (float renders; the reference uses pow).
    static constexpr int kSpecularTableSize = 1024;
    std::vector<float> specularTable;

    // The SIMD visibility filter of the composite kernel (16-bit voxels, float renders).
    VisibilityFlags visibility;

    double valueSpan = 1;  // the volume's value range (brick bounds, or the voxels without a grid)

    std::vector<std::uint8_t> brickEmpty;  // per brick of inputs.grid: no visible sample
    // A coarser level over the bricks, so that rays cross air in few steps: cells of
    // kMacro^3 bricks, empty when all their bricks are, with the bounds of their bricks.
    static constexpr int kMacro = 4;
    Vec3i macroDims{1, 1, 1};
    std::vector<std::uint8_t> macroEmpty;
    std::vector<float> macroMin, macroMax;
};

// The tables for prep's appearance, mode and sample distance (prep's fields up to them are
// set).
std::shared_ptr<const AppearanceTables> buildTables(const Prepared& prep,
                                                    const Volume& volume,
                                                    const AppearanceTables::Inputs& inputs);

}  // namespace lucent::render
