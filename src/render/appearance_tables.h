// Private to the render module: what frames derive from the appearance, the sample distance and
// the volume's brick grid, kept by Renderer while those stay the same so that a moving camera
// does not rebuild them.
#pragma once

#include <lucent/transfer/lookup_table.h>
#include <lucent/volume/min_max_grid.h>
#include <lucent/volume/sampling.h>
#include <lucent/volume/volume.h>

#include <array>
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

// Pre-integrated classification (composite, float renders, no gradient opacity): the colour
// and opacity of a ray segment of one step whose value runs linearly from `front` to `back`,
// on kSize x kSize grid values over the baked table's range, read with bilinear interpolation.
// Opacity is for the frame's step (correct for any step); colour is not premultiplied.
struct PreIntegrationTable {
    static constexpr int kSize = 256;       // 1.3 MB (docs/PERFORMANCE.md, issue 16)
    float lower = 0, invBin = 1, last = 0;  // grid value g at lower + g / invBin, g <= last
    int stride = kSize + 1;                 // entries per front row (with a guard column)
    std::vector<float> alpha;               // [front * stride + back], + a guard row
    std::vector<float> rgb;                 // the same, stride 4
    // Grid positions [0, g) holding a visible value within a grid step: count[g]. A segment
    // over grid positions [lo, hi] may be visible when count[hi + 2] > count[lo].
    std::vector<std::int32_t> visibleBefore;

    bool empty() const { return alpha.empty(); }

    // Fills the table for `stepMm` from the appearance's transfer functions.
    static PreIntegrationTable build(const transfer::Appearance& app,
                                     double lower,
                                     double upper,
                                     double stepMm);

    // false for an invisible segment (rgba untouched), else its colour and opacity.
    [[gnu::always_inline]] bool visible(float front, float back, std::array<float, 4>& rgba) const {
        using L = Lanes<float>;
        int i, j;
        float fi, fj;
        tablePosition<L>(front, lower, invBin, last, i, fi);
        tablePosition<L>(back, lower, invBin, last, j, fj);
        const std::size_t e = std::size_t(i) * std::size_t(stride) + std::size_t(j);
        auto at = [&](const float* t, std::size_t k, std::size_t n) {
            const float a = t[k * n] + fj * (t[(k + 1) * n] - t[k * n]);
            const float b =
                t[(k + stride) * n] + fj * (t[(k + stride + 1) * n] - t[(k + stride) * n]);
            return a + fi * (b - a);
        };
        const float a = at(alpha.data(), e, 1);
        if (!(a > 0.0f))
            return false;
        rgba = {at(rgb.data(), e, 4), at(rgb.data() + 1, e, 4), at(rgb.data() + 2, e, 4), a};
        return true;
    }
};

// Pre-integration is worth it for an opacity function with a visible value run narrower than
// this fraction of its domain (which point samples half a voxel apart step over); on smooth
// functions point classification stays closer to the reference (docs/PERFORMANCE.md, issue 16).
inline constexpr double kThinRunFraction = 0.02;

// An opacity function with a visible run narrower than kThinRunFraction of its domain.
bool hasThinOpacityRun(const transfer::Appearance& app);

// Float composite renders without gradient opacity whose opacity function has a thin run
// classify segments with the pre-integrated table (the reference, the oracle, never does).
inline bool preintegrates(RenderMode mode, const transfer::Appearance& app, bool reference) {
    return !reference && mode == RenderMode::Composite && app.gradientOpacity.empty() &&
           hasThinOpacityRun(app);
}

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

    // Pre-integrated classification (empty: point classification).
    PreIntegrationTable preintegration;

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
