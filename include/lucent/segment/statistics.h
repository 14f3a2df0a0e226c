// Per-label measurements of a segmentation over an anatomy volume (`lucent stats`).
#pragma once

#include <lucent/core/parallel.h>
#include <lucent/core/result.h>
#include <lucent/segment/color_table.h>
#include <lucent/segment/label_map.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <string>
#include <vector>

namespace lucent::segment {

struct SegmentStatistics {
    int label = 0;
    std::string name;
    // Size in the label map's own grid: its voxels and their volume.
    std::int64_t voxels = 0;
    double volumeMl = 0;
    // The anatomy's values at its voxel centres whose nearest label-map voxel has this label
    // (as a segment is measured on the image it was drawn on). NaN when there are none.
    std::int64_t anatomyVoxels = 0;
    double mean = 0;
    double min = 0;
    double max = 0;
    double stdDev = 0;  // population standard deviation
};

// One entry per label present in `labels` (ascending), named from `table`. Deterministic for
// any thread count. Cancelled when `progress` returns false.
Result<std::vector<SegmentStatistics>> computeStatistics(const Volume& anatomy,
                                                         const LabelMap& labels,
                                                         const ColorTable& table,
                                                         const ProgressFn& progress = {},
                                                         int threads = 0);

}  // namespace lucent::segment
