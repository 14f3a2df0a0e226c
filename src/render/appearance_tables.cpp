#include "render/appearance_tables.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lucent::render {

void VisibilityFlags::buildIntervals() {
    intervalCount = 0;
    const auto count = static_cast<std::int64_t>(flags.size());
    for (std::int64_t i = 0; i < count;) {
        if (!flags[std::size_t(i)]) {
            ++i;
            continue;
        }
        std::int64_t j = i;
        while (j < count && flags[std::size_t(j)]) ++j;
        if (intervalCount == kMaxIntervals) {
            intervalCount = 0;
            return;
        }
        // Positions t in [i, j) read flagged entries; the ends get the whole table beyond.
        intervalLo[intervalCount] = i == 0 ? -1e30f : float(i);
        intervalHi[intervalCount] = j >= count - 1 ? 1e30f : float(j);
        ++intervalCount;
        i = j;
    }
    if (intervalCount == 0) {  // nothing visible: one empty interval
        intervalLo[0] = 1e30f;
        intervalHi[0] = -1e30f;
        intervalCount = 1;
    }
}

namespace {

// Which bricks hold no visible sample for this mode (composite and isosurface; the
// projection modes skip by their running extreme instead).
std::vector<std::uint8_t> emptyBricks(const Prepared& prep, const MinMaxGrid& grid, double pad) {
    std::vector<std::uint8_t> empty(static_cast<std::size_t>(grid.brickCount()), 0);
    const auto ranges = prep.appearance->visibleValueRanges();
    for (std::int64_t b = 0; b < grid.brickCount(); ++b) {
        const double lo = grid.minValue(b), hi = grid.maxValue(b);
        bool visible = false;
        if (prep.mode == RenderMode::Isosurface) {
            for (const auto& iso : prep.isos)
                visible = visible || (iso.value >= lo && iso.value <= hi);
        } else {
            for (const auto& r : ranges)
                visible = visible || (r.lower - pad <= hi && r.upper + pad >= lo);
        }
        empty[static_cast<std::size_t>(b)] = visible ? 0 : 1;
    }
    return empty;
}

// The coarse level over the bricks (AppearanceTables::kMacro^3 bricks per cell): empty when
// all its bricks are, with the bounds of their bricks.
void buildMacroLevel(const MinMaxGrid& grid, AppearanceTables& t) {
    constexpr int k = AppearanceTables::kMacro;
    const Vec3i nb = grid.brickDims();
    const Vec3i nm{(nb.x + k - 1) / k, (nb.y + k - 1) / k, (nb.z + k - 1) / k};
    const auto count = static_cast<std::size_t>(nm.x * nm.y * nm.z);
    t.macroDims = nm;
    t.macroEmpty.assign(count, 1);
    t.macroMin.assign(count, std::numeric_limits<float>::infinity());
    t.macroMax.assign(count, -std::numeric_limits<float>::infinity());
    for (std::int64_t z = 0; z < nb.z; ++z) {
        for (std::int64_t y = 0; y < nb.y; ++y) {
            for (std::int64_t x = 0; x < nb.x; ++x) {
                const std::int64_t b = grid.brickIndex(x, y, z);
                const auto m = static_cast<std::size_t>(x / k + nm.x * (y / k + nm.y * (z / k)));
                t.macroEmpty[m] &= t.brickEmpty[std::size_t(b)];
                t.macroMin[m] = std::min(t.macroMin[m], grid.minValue(b));
                t.macroMax[m] = std::max(t.macroMax[m], grid.maxValue(b));
            }
        }
    }
}

// The value range the shading fade-in scales with: the brick bounds' (exact, cheap) or the
// voxels'.
double valueSpan(const Volume& volume, const MinMaxGrid* grid) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    if (grid) {
        for (std::int64_t b = 0; b < grid->brickCount(); ++b) {
            lo = std::min(lo, double(grid->minValue(b)));
            hi = std::max(hi, double(grid->maxValue(b)));
        }
    } else {
        const ValueRange r = volume.range();
        lo = r.min;
        hi = r.max;
    }
    return std::isfinite(hi - lo) && hi > lo ? hi - lo : 1.0;
}

}  // namespace

std::shared_ptr<const AppearanceTables> buildTables(const Prepared& prep,
                                                    const Volume& volume,
                                                    const AppearanceTables::Inputs& inputs) {
    auto t = std::make_shared<AppearanceTables>();
    t->inputs = inputs;
    const auto& app = *prep.appearance;
    t->specularTable.resize(AppearanceTables::kSpecularTableSize + 1);
    for (int i = 0; i <= AppearanceTables::kSpecularTableSize; ++i) {
        t->specularTable[std::size_t(i)] =
            float(std::pow(double(i) / AppearanceTables::kSpecularTableSize, prep.specularPower));
    }
    t->valueSpan = valueSpan(volume, inputs.grid);
    if (!inputs.reference) {
        // With gradient opacity the correction needs the product alpha * g(|grad|): bake the
        // uncorrected opacity and correct per sample.
        t->lut = transfer::BakedLookupTable::bake(
            app, prep.gradientOpacity ? app.referenceStepMm : prep.stepMm);
    }
    if (!inputs.reference && inputs.simd) {
        // Flags for the SIMD filter: entry i may be visible when any opacity in i-2 .. i+3 is.
        const auto& e = t->lut.entries();
        const auto count = static_cast<std::int64_t>(e.size());
        VisibilityFlags& v = t->visibility;
        v.lower = float(t->lut.lowerValue());
        v.invBin = t->lut.inverseBinWidth();
        v.last = float(count - 1);
        v.flags.assign(e.size() + 1, 0);
        for (std::int64_t i = 0; i < count; ++i) {
            if (!(e[std::size_t(i)][3] > 0.0f))
                continue;
            for (std::int64_t k = std::max<std::int64_t>(0, i - 3); k <= std::min(count, i + 2);
                 ++k) {
                v.flags[std::size_t(k)] = 1;
            }
        }
    }
    t->visibility.buildIntervals();
    if (inputs.grid) {
        const double pad = inputs.reference ? 1e-9 : t->lut.binWidth();
        t->brickEmpty = emptyBricks(prep, *inputs.grid, pad);
        buildMacroLevel(*inputs.grid, *t);
    }
    return t;
}

}  // namespace lucent::render
