#include "render/appearance_tables.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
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

bool hasThinOpacityRun(const transfer::Appearance& app) {
    const auto& points = app.scalarOpacity.points();
    if (points.size() < 2)
        return false;
    const double domain = points.back().x - points.front().x;
    for (const auto& r : app.visibleValueRanges()) {
        if (r.upper - r.lower < kThinRunFraction * domain)
            return true;
    }
    return false;
}

PreIntegrationTable PreIntegrationTable::build(const transfer::Appearance& app,
                                               double lower,
                                               double upper,
                                               double stepMm) {
    constexpr int n = kSize;
    PreIntegrationTable t;
    const double w = upper > lower ? (upper - lower) / (n - 1) : 1.0;
    t.lower = float(lower);
    t.invBin = float(1.0 / w);
    t.last = float(n - 1);
    // The transfer functions at the half-grid values h / 2 (h = 0 .. 2 (n - 1)): linear colour,
    // log transmittance per reference step, and how many of h' < h are visible.
    const int nh = 2 * (n - 1) + 1;
    std::vector<std::array<float, 3>> col(static_cast<std::size_t>(nh));
    std::vector<double> logT(static_cast<std::size_t>(nh));
    std::vector<std::int32_t> visBefore(std::size_t(nh) + 1, 0);
    for (int h = 0; h < nh; ++h) {
        const double v = lower + 0.5 * w * h;
        const auto c = app.color.evaluate(v);
        col[std::size_t(h)] = {float(transfer::srgbToLinear(c[0])),
                               float(transfer::srgbToLinear(c[1])),
                               float(transfer::srgbToLinear(c[2]))};
        const double a = std::clamp(app.scalarOpacity.evaluate(v), 0.0, 1.0);
        logT[std::size_t(h)] = a >= 1.0 ? -std::numeric_limits<double>::infinity() : std::log1p(-a);
        visBefore[std::size_t(h) + 1] = visBefore[std::size_t(h)] + (a > 0.0 ? 1 : 0);
    }
    // The nearest odd h (a piece's midpoint) at or after / at or before h with opacity > 0:
    // the pieces before it are invisible and skipped.
    std::vector<int> nextOdd(static_cast<std::size_t>(nh) + 1, nh),
        prevOdd(static_cast<std::size_t>(nh), -1);
    for (int h = nh - 1; h >= 0; --h) {
        const bool vis = h % 2 == 1 && visBefore[std::size_t(h) + 1] > visBefore[std::size_t(h)];
        nextOdd[std::size_t(h)] = vis ? h : nextOdd[std::size_t(h) + 1];
    }
    for (int h = 0; h < nh; ++h) {
        const bool vis = h % 2 == 1 && visBefore[std::size_t(h) + 1] > visBefore[std::size_t(h)];
        prevOdd[std::size_t(h)] = vis ? h : h > 0 ? prevOdd[std::size_t(h) - 1] : -1;
    }
    // sub[k][h]: the opacity of a k-th of the step at half-grid value h (a segment across k grid
    // steps is integrated as k pieces, one per grid step, each at its midpoint's value).
    const double ratio = stepMm / app.referenceStepMm;
    std::vector<float> sub(std::size_t(n) * std::size_t(nh));
    for (int k = 1; k < n; ++k) {
        for (int h = 0; h < nh; ++h) {
            sub[std::size_t(k) * std::size_t(nh) + std::size_t(h)] =
                float(-std::expm1(logT[std::size_t(h)] * ratio / k));
        }
    }
    const std::size_t stride = std::size_t(t.stride);
    t.alpha.assign(stride * stride, 0.0f);
    t.rgb.assign(stride * stride * 4, 0.0f);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            const int k = std::abs(j - i);
            const int hLo = 2 * std::min(i, j), hHi = 2 * std::max(i, j);
            float alpha = 0, r = 0, g = 0, b = 0;
            if (visBefore[std::size_t(hHi) + 1] > visBefore[std::size_t(hLo)]) {
                if (k == 0) {
                    alpha = sub[nh + std::size_t(hLo)];  // one piece of the whole step
                    r = alpha * col[std::size_t(hLo)][0];
                    g = alpha * col[std::size_t(hLo)][1];
                    b = alpha * col[std::size_t(hLo)][2];
                } else {
                    // Front to back over the pieces, premultiplied; stop once opaque.
                    const float* a = sub.data() + std::size_t(k) * std::size_t(nh);
                    const int dir = j > i ? 1 : -1;
                    float tr = 1;
                    const int first =
                        dir > 0 ? nextOdd[std::size_t(2 * i + 1)] : prevOdd[std::size_t(2 * i - 1)];
                    const int m0 = dir > 0 ? (first - (2 * i + 1)) / 2 : ((2 * i - 1) - first) / 2;
                    for (int m = std::max(0, m0), h = 2 * i + dir * (2 * m + 1);
                         m < k && tr > 1e-6f; ++m, h += 2 * dir) {
                        const float wgt = tr * a[h];
                        r += wgt * col[std::size_t(h)][0];
                        g += wgt * col[std::size_t(h)][1];
                        b += wgt * col[std::size_t(h)][2];
                        tr -= wgt;
                    }
                    alpha = 1 - tr;
                }
            }
            const std::size_t e = std::size_t(i) * stride + std::size_t(j);
            t.alpha[e] = alpha;
            // Not premultiplied (the kernel weighs it by the opacity); where nothing is
            // visible, the back value's colour.
            const auto& cb = col[std::size_t(2 * j)];
            const float inv = alpha > 0 ? 1.0f / alpha : 0.0f;
            t.rgb[4 * e] = alpha > 0 ? r * inv : cb[0];
            t.rgb[4 * e + 1] = alpha > 0 ? g * inv : cb[1];
            t.rgb[4 * e + 2] = alpha > 0 ? b * inv : cb[2];
        }
    }
    // The guard row and column repeat the last entries (bilinear reads of the last position).
    for (std::size_t i = 0; i <= std::size_t(n); ++i) {
        const std::size_t from[2] = {std::min(i, std::size_t(n - 1)) * stride + std::size_t(n - 1),
                                     std::size_t(n - 1) * stride + std::min(i, std::size_t(n - 1))};
        const std::size_t to[2] = {i * stride + std::size_t(n), std::size_t(n) * stride + i};
        for (int s = 0; s < 2; ++s) {
            t.alpha[to[s]] = t.alpha[from[s]];
            for (int c = 0; c < 4; ++c)
                t.rgb[4 * to[s] + std::size_t(c)] = t.rgb[4 * from[s] + std::size_t(c)];
        }
    }
    // Grid positions with a visible half-grid value within one grid step, counted.
    t.visibleBefore.assign(std::size_t(n) + 2, 0);
    for (int g = 0; g <= n; ++g) {
        const int lo = std::max(0, 2 * g - 2), hi = std::min(nh - 1, 2 * g + 2);
        const bool vis = g < n && visBefore[std::size_t(hi) + 1] > visBefore[std::size_t(lo)];
        t.visibleBefore[std::size_t(g) + 1] = t.visibleBefore[std::size_t(g)] + (vis ? 1 : 0);
    }
    return t;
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
    const bool preintegrate = preintegrates(inputs.mode, app, inputs.reference);
    if (preintegrate) {
        t->preintegration =
            PreIntegrationTable::build(app, t->lut.lowerValue(), t->lut.upperValue(), prep.stepMm);
    }
    if (inputs.grid) {
        // Pre-integration blurs the table by a grid step: a brick that near a visible value is
        // kept.
        const double pad = inputs.reference ? 1e-9
                           : preintegrate
                               ? t->lut.binWidth() + 1.0 / double(t->preintegration.invBin)
                               : t->lut.binWidth();
        t->brickEmpty = emptyBricks(prep, *inputs.grid, pad);
        buildMacroLevel(*inputs.grid, *t);
    }
    return t;
}

}  // namespace lucent::render
