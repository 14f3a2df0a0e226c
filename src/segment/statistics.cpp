#include <lucent/segment/statistics.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace lucent::segment {

namespace {

// Welford's running mean and sum of squared deviations, mergeable (Chan et al.) so that
// blocks of slices accumulate independently and merge in a fixed order.
struct Accumulator {
    std::int64_t n = 0;
    double mean = 0;
    double m2 = 0;
    double min = std::numeric_limits<double>::infinity();
    double max = -std::numeric_limits<double>::infinity();

    void add(double v) {
        ++n;
        const double delta = v - mean;
        mean += delta / static_cast<double>(n);
        m2 += delta * (v - mean);
        min = std::min(min, v);
        max = std::max(max, v);
    }
    void merge(const Accumulator& o) {
        if (o.n == 0)
            return;
        const double total = static_cast<double>(n + o.n);
        const double delta = o.mean - mean;
        mean += delta * static_cast<double>(o.n) / total;
        m2 += o.m2 + delta * delta * static_cast<double>(n) * static_cast<double>(o.n) / total;
        n += o.n;
        min = std::min(min, o.min);
        max = std::max(max, o.max);
    }
};

// Slices of the anatomy [kBegin, kEnd) into `accumulators` (one per present label, by dense
// index). Each anatomy voxel centre takes the label of its nearest label-map voxel.
template <class T>
void accumulateSlices(std::span<const T> values,
                      const VolumeGeometry& anatomy,
                      const LabelMap& labels,
                      const std::vector<int>& denseIndex,
                      std::int64_t kBegin,
                      std::int64_t kEnd,
                      std::vector<Accumulator>& accumulators) {
    const Affine3 labelFromAnatomy = labels.geometry().indexFromWorld() * anatomy.worldFromIndex();
    const Vec3d stepI = labelFromAnatomy.linear.col(0);
    const auto& d = anatomy.dims;
    for (std::int64_t k = kBegin; k < kEnd; ++k) {
        for (std::int64_t j = 0; j < d.y; ++j) {
            Vec3d p = labelFromAnatomy.apply({0, double(j), double(k)});
            const std::size_t row = static_cast<std::size_t>(d.x * (j + d.y * k));
            for (std::int64_t i = 0; i < d.x; ++i, p += stepI) {
                const int label =
                    labels.labelAtIndex(static_cast<std::int64_t>(std::floor(p.x + 0.5)),
                                        static_cast<std::int64_t>(std::floor(p.y + 0.5)),
                                        static_cast<std::int64_t>(std::floor(p.z + 0.5)));
                if (label == 0)
                    continue;
                accumulators[static_cast<std::size_t>(denseIndex[static_cast<std::size_t>(label)])]
                    .add(static_cast<double>(values[row + static_cast<std::size_t>(i)]));
            }
        }
    }
}

}  // namespace

Result<std::vector<SegmentStatistics>> computeStatistics(const Volume& anatomy,
                                                         const LabelMap& labels,
                                                         const ColorTable& table,
                                                         const ProgressFn& progress,
                                                         int threads) {
    const std::vector<int>& present = labels.labels();
    std::vector<int> denseIndex(static_cast<std::size_t>(kMaxLabel) + 1, -1);
    for (std::size_t n = 0; n < present.size(); ++n) {
        denseIndex[static_cast<std::size_t>(present[n])] = static_cast<int>(n);
    }
    // A fixed block count (not the thread count) keeps the merge order, and so the sums,
    // identical for any number of threads; fewer blocks when there are many labels.
    const std::int64_t nz = anatomy.dims().z;
    const std::int64_t maxBlocks = present.size() > 4096 ? 8 : 64;
    const std::int64_t blocks = std::clamp<std::int64_t>(nz, 1, maxBlocks);
    std::vector<std::vector<Accumulator>> perBlock(static_cast<std::size_t>(blocks),
                                                   std::vector<Accumulator>(present.size()));
    std::atomic<std::int64_t> done{0};
    std::atomic<bool> cancelled{false};
    parallelFor(
        blocks,
        [&](std::int64_t b) {
            if (cancelled.load())
                return;
            visitVoxels(anatomy, [&](auto values) {
                accumulateSlices(values, anatomy.geometry(), labels, denseIndex, nz * b / blocks,
                                 nz * (b + 1) / blocks, perBlock[static_cast<std::size_t>(b)]);
            });
            const double fraction = double(done.fetch_add(1) + 1) / double(blocks);
            if (progress && !progress(fraction))
                cancelled.store(true);
        },
        threads);
    if (cancelled.load()) {
        return makeError(ErrorCode::Cancelled, "segment statistics cancelled");
    }

    const auto counts = labels.voxelCounts();
    const Vec3d s = labels.geometry().spacingMm;
    const double voxelMl = s.x * s.y * s.z / 1000.0;
    std::vector<SegmentStatistics> result;
    for (std::size_t n = 0; n < present.size(); ++n) {
        Accumulator total;
        for (const auto& block : perBlock) total.merge(block[n]);
        SegmentStatistics stats;
        stats.label = present[n];
        stats.name = table.styleOf(present[n]).name;
        stats.voxels = counts[static_cast<std::size_t>(present[n])];
        stats.volumeMl = static_cast<double>(stats.voxels) * voxelMl;
        stats.anatomyVoxels = total.n;
        const double nan = std::numeric_limits<double>::quiet_NaN();
        stats.mean = total.n ? total.mean : nan;
        stats.min = total.n ? total.min : nan;
        stats.max = total.n ? total.max : nan;
        stats.stdDev = total.n ? std::sqrt(total.m2 / static_cast<double>(total.n)) : nan;
        result.push_back(std::move(stats));
    }
    return result;
}

}  // namespace lucent::segment
