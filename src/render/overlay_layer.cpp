#include "render/overlay_layer.h"

#include <lucent/core/parallel.h>
#include <lucent/transfer/appearance.h>
#include <lucent/transfer/lookup_table.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/appearance_tables.h"

namespace lucent::render {

namespace {

// The classification table of float renders (OverlayPrepared::table).
void bakeTable(OverlayPrepared& o) {
    constexpr int n = OverlayPrepared::kTable;
    o.table.assign(2 * (n + 2), {0, 0, 0, 0});
    for (int side = 0; side < (o.twoSided ? 2 : 1); ++side) {
        for (int i = 0; i <= n + 1; ++i) {
            const double t = std::min(1.0, double(i) / n);
            const Vec3f c = overlay::colorAt(o.style.colormap, float(side ? -t : t));
            const double a =
                transfer::correctOpacity(overlayOpacityAt(o.style, t), o.opacityExponent, 1.0);
            o.table[std::size_t(side * (n + 2) + i)] = {
                float(transfer::srgbToLinear(c.x)), float(transfer::srgbToLinear(c.y)),
                float(transfer::srgbToLinear(c.z)), float(a)};
        }
    }
}

// Which overlay bricks may hold a visible sample: any voxel (of the brick and its one voxel
// of overlap) at or above the threshold, less a margin for float rounding of the trilinear
// sum. A trilinear value lies between its corners, so a brick without one is invisible.
void findVisibleBricks(OverlayPrepared& o, int threads) {
    constexpr int k = OverlayPrepared::kBrick;
    const Vec3i d = o.dims;
    o.nb = {(d.x + k - 1) / k, (d.y + k - 1) / k, (d.z + k - 1) / k};
    o.brickVisible.assign(std::size_t(o.nb.x) * std::size_t(o.nb.y) * std::size_t(o.nb.z), 0);
    const double low = o.style.low;
    const double threshold = low - 1e-5 * (std::fabs(low) + 1e-3);
    const bool twoSided = o.twoSided;
    using I = std::int64_t;
    parallelFor(
        o.nb.z,
        [&](I bz) {
            for (I by = 0; by < o.nb.y; ++by) {
                for (I bx = 0; bx < o.nb.x; ++bx) {
                    bool visible = false;
                    for (I z = bz * k; !visible && z <= std::min(d.z - 1, bz * k + k); ++z) {
                        for (I y = by * k; !visible && y <= std::min(d.y - 1, by * k + k); ++y) {
                            const float* row = o.values + d.x * (y + d.y * z);
                            for (I x = bx * k; x <= std::min(d.x - 1, bx * k + k); ++x) {
                                const double v = twoSided ? std::fabs(row[x]) : row[x];
                                if (v >= threshold) {
                                    visible = true;
                                    break;
                                }
                            }
                        }
                    }
                    o.brickVisible[std::size_t(bx + o.nb.x * (by + o.nb.y * bz))] = visible ? 1 : 0;
                }
            }
        },
        threads);
    constexpr double inf = std::numeric_limits<double>::infinity();
    o.visibleLower = {inf, inf, inf};
    o.visibleUpper = {-inf, -inf, -inf};
    for (I bz = 0; bz < o.nb.z; ++bz) {
        for (I by = 0; by < o.nb.y; ++by) {
            for (I bx = 0; bx < o.nb.x; ++bx) {
                if (!o.brickVisible[std::size_t(bx + o.nb.x * (by + o.nb.y * bz))])
                    continue;
                const I b[3] = {bx, by, bz};
                for (int a = 0; a < 3; ++a) {
                    // Samples clamp to the voxel centres; the box edge is half a voxel out.
                    const double lo = b[a] == 0 ? -0.5 : double(b[a] * k);
                    const double hi =
                        b[a] == o.nb[a] - 1 ? double(d[a]) - 0.5 : double(b[a] * k + k);
                    o.visibleLower[a] = std::min(o.visibleLower[a], lo);
                    o.visibleUpper[a] = std::max(o.visibleUpper[a], hi);
                }
            }
        }
    }
}

// Whether a visible overlay brick meets the overlay-index box [lo, hi].
bool reachesVisible(const OverlayPrepared& o, const Vec3d& lo, const Vec3d& hi) {
    constexpr int k = OverlayPrepared::kBrick;
    std::int64_t b0[3], b1[3];
    for (int a = 0; a < 3; ++a) {
        const double l = std::max(lo[a], o.visibleLower[a]);
        const double h = std::min(hi[a], o.visibleUpper[a]);
        if (!(l <= h))
            return false;
        const double maxIndex = double(o.dims[a] - 1);
        const auto brickOf = [&](double x) {
            const auto b = static_cast<std::int64_t>(std::clamp(x, 0.0, maxIndex) / k);
            return std::min<std::int64_t>(b, o.nb[a] - 1);
        };
        b0[a] = brickOf(l);
        b1[a] = brickOf(h);
    }
    for (std::int64_t z = b0[2]; z <= b1[2]; ++z) {
        for (std::int64_t y = b0[1]; y <= b1[1]; ++y) {
            for (std::int64_t x = b0[0]; x <= b1[0]; ++x) {
                if (o.brickVisible[std::size_t(x + o.nb.x * (y + o.nb.y * z))])
                    return true;
            }
        }
    }
    return false;
}

// The anatomy's masks with the bricks a visible overlay brick reaches kept (and their coarse
// cells): empty-space skipping must not step over what the overlay shows.
void keepOverlayBricks(OverlayPrepared& o, const MinMaxGrid& grid, const AppearanceTables& t) {
    const Vec3i nb = grid.brickDims(), size = grid.brickSize();
    o.brickEmpty = t.brickEmpty;
    using I = std::int64_t;
    for (I bz = 0; bz < nb.z; ++bz) {
        for (I by = 0; by < nb.y; ++by) {
            for (I bx = 0; bx < nb.x; ++bx) {
                const auto b = std::size_t(grid.brickIndex(bx, by, bz));
                if (!o.brickEmpty[b])
                    continue;
                // The brick's samples span index [b*size, (b+1)*size] (and the half voxel
                // outside the first and last voxel centres).
                const I bi[3] = {bx, by, bz};
                constexpr double inf = std::numeric_limits<double>::infinity();
                Vec3d lo{inf, inf, inf}, hi{-inf, -inf, -inf};
                for (int corner = 0; corner < 8; ++corner) {
                    Vec3d p;
                    for (int a = 0; a < 3; ++a) {
                        const I e = (corner >> a) & 1;
                        p[a] = double((bi[a] + e) * size[a]) + (e ? 0.5 : -0.5);
                    }
                    for (int a = 0; a < 3; ++a) {
                        const double* m = o.overlayFromIndex[a];
                        const double q = m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3];
                        lo[a] = std::min(lo[a], q - 1);
                        hi[a] = std::max(hi[a], q + 1);
                    }
                }
                if (reachesVisible(o, lo, hi))
                    o.brickEmpty[b] = 0;
            }
        }
    }
    constexpr int k = AppearanceTables::kMacro;
    const Vec3i nm = t.macroDims;
    o.macroEmpty.assign(std::size_t(nm.x) * std::size_t(nm.y) * std::size_t(nm.z), 1);
    for (I z = 0; z < nb.z; ++z) {
        for (I y = 0; y < nb.y; ++y) {
            for (I x = 0; x < nb.x; ++x) {
                const auto m = std::size_t(x / k + nm.x * (y / k + nm.y * (z / k)));
                o.macroEmpty[m] &= o.brickEmpty[std::size_t(grid.brickIndex(x, y, z))];
            }
        }
    }
}

// The prepared overlay, without its inputs (null: nowhere visible).
std::unique_ptr<OverlayPrepared> build(const Scene& scene,
                                       const Prepared& prep,
                                       const MinMaxGrid* grid,
                                       int threads);

}  // namespace

std::shared_ptr<const OverlayPrepared> prepareOverlay(
    const Scene& scene,
    const Prepared& prep,
    const MinMaxGrid* grid,
    int threads,
    const std::shared_ptr<const AppearanceTables>& tables,
    std::shared_ptr<const OverlayPrepared>* cache) {
    if (!scene.overlay || !scene.overlay->volume)
        return nullptr;
    OverlayPrepared::Inputs inputs{scene.overlay->volume,
                                   scene.volume,
                                   scene.overlay->style,
                                   prep.stepMm,
                                   scene.appearance.referenceStepMm,
                                   tables,
                                   grid,
                                   prep.reference};
    // Only tables kept across frames make the masks reusable.
    const bool reusable = cache && tables && tables.get() == prep.tables;
    if (reusable && *cache && (*cache)->inputs == inputs)
        return *cache;
    auto built = build(scene, prep, grid, threads);
    if (built)
        built->inputs = std::move(inputs);
    std::shared_ptr<const OverlayPrepared> shared = std::move(built);
    if (reusable)
        *cache = shared;
    return shared;
}

namespace {

std::unique_ptr<OverlayPrepared> build(const Scene& scene,
                                       const Prepared& prep,
                                       const MinMaxGrid* grid,
                                       int threads) {
    const Volume& volume = *scene.overlay->volume;
    auto o = std::make_unique<OverlayPrepared>();
    o->dims = volume.dims();
    if (volume.type() == VoxelType::Float32) {
        o->values = volume.voxels<float>().data();
    } else {
        o->copy.resize(std::size_t(volume.voxelCount()));
        visitVoxels(volume, [&](auto span) {
            std::transform(span.begin(), span.end(), o->copy.begin(),
                           [](auto v) { return float(v); });
        });
        o->values = o->copy.data();
    }
    o->style = scene.overlay->style;
    o->twoSided = o->style.colormap == overlay::Colormap::TwoSided;
    o->opacityExponent = prep.stepMm / scene.appearance.referenceStepMm;
    findVisibleBricks(*o, threads);
    if (!(o->visibleLower.x <= o->visibleUpper.x) || !(o->style.opacity > 0))
        return nullptr;
    // overlay index = indexFromWorld(overlay) * worldFromIndex(anatomy) * anatomy index.
    const Affine3 m = volume.indexFromWorld() * scene.volume->worldFromIndex();
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) o->overlayFromIndex[r][c] = m.linear.m[r][c];
        o->overlayFromIndex[r][3] = m.translation[r];
    }
    if (!prep.reference)
        bakeTable(*o);
    if (grid && prep.tables && !prep.tables->brickEmpty.empty())
        keepOverlayBricks(*o, *grid, *prep.tables);
    return o;
}

}  // namespace

}  // namespace lucent::render
