#include <lucent/core/parallel.h>
#include <lucent/volume/min_max_grid.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lucent {

MinMaxGrid MinMaxGrid::build(const Volume& volume, const Vec3i& brickSize, int nThreads) {
    LUCENT_CHECK(brickSize.x >= 1 && brickSize.y >= 1 && brickSize.z >= 1);
    MinMaxGrid g;
    g.brickSize_ = brickSize;
    g.source_ = volume.bytes().data();
    const Vec3i d = volume.dims();
    g.volumeDims_ = d;
    auto bricksFor = [&](std::int64_t n, std::int64_t size) {
        return std::max<std::int64_t>(1, (n + size - 1) / size);
    };
    g.brickDims_ = {bricksFor(d.x, brickSize.x), bricksFor(d.y, brickSize.y),
                    bricksFor(d.z, brickSize.z)};
    const auto count = static_cast<std::size_t>(g.brickCount());
    g.min_.assign(count, std::numeric_limits<float>::infinity());
    g.max_.assign(count, -std::numeric_limits<float>::infinity());
    visitVoxels(volume, [&](auto span) {
        // One slab of bricks (fixed bz) per work item: items write disjoint entries.
        parallelFor(
            g.brickDims_.z,
            [&](std::int64_t bz) {
                const std::int64_t k0 = bz * brickSize.z, k1 = std::min(d.z - 1, k0 + brickSize.z);
                for (std::int64_t by = 0; by < g.brickDims_.y; ++by) {
                    const std::int64_t j0 = by * brickSize.y,
                                       j1 = std::min(d.y - 1, j0 + brickSize.y);
                    for (std::int64_t bx = 0; bx < g.brickDims_.x; ++bx) {
                        const std::int64_t i0 = bx * brickSize.x,
                                           i1 = std::min(d.x - 1, i0 + brickSize.x);
                        float lo = std::numeric_limits<float>::infinity();
                        float hi = -lo;
                        for (std::int64_t k = k0; k <= k1; ++k) {
                            for (std::int64_t j = j0; j <= j1; ++j) {
                                const auto* row = span.data() + volume.linearIndex(0, j, k);
                                for (std::int64_t i = i0; i <= i1; ++i) {
                                    const auto v = static_cast<float>(row[i]);
                                    lo = std::min(lo, v);
                                    hi = std::max(hi, v);
                                }
                            }
                        }
                        // NaN voxels: make the brick span everything so it is never skipped.
                        if (!(lo <= hi)) {
                            lo = -std::numeric_limits<float>::infinity();
                            hi = std::numeric_limits<float>::infinity();
                        }
                        const auto b = static_cast<std::size_t>(g.brickIndex(bx, by, bz));
                        g.min_[b] = lo;
                        g.max_[b] = hi;
                    }
                }
            },
            nThreads);
    });
    return g;
}

}  // namespace lucent
