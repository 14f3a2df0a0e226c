#include <lucent/segment/label_map.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace lucent::segment {

namespace {

std::string voxelName(const Volume& volume, std::int64_t linear) {
    const auto& d = volume.dims();
    const std::int64_t i = linear % d.x;
    const std::int64_t j = (linear / d.x) % d.y;
    const std::int64_t k = linear / (d.x * d.y);
    return "(" + std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) + ")";
}

struct NonLabel {
    std::int64_t voxel = -1;  // -1: every value is a label
    double value = 0;
};

template <class T>
NonLabel firstNonLabel(std::span<const T> voxels) {
    for (std::size_t n = 0; n < voxels.size(); ++n) {
        const double v = static_cast<double>(voxels[n]);
        if (!(v >= 0 && v <= kMaxLabel && v == std::floor(v))) {
            return {static_cast<std::int64_t>(n), v};
        }
    }
    return {};
}

template <class T>
std::vector<std::int64_t> countLabels(std::span<const T> voxels) {
    std::vector<std::int64_t> counts(kMaxLabel + 1, 0);
    for (const T v : voxels) ++counts[static_cast<std::size_t>(v)];
    return counts;
}

}  // namespace

Result<LabelMap> LabelMap::fromVolume(Volume volume, const std::filesystem::path& source) {
    const NonLabel bad =
        visitVoxels(std::as_const(volume), [](auto voxels) { return firstNonLabel(voxels); });
    if (bad.voxel >= 0) {
        return makeError(ErrorCode::InvalidFormat,
                         "is not a label map: voxel " + voxelName(volume, bad.voxel) + " holds " +
                             std::to_string(bad.value) + "; labels are integers 0 to " +
                             std::to_string(kMaxLabel),
                         source);
    }
    LabelMap map;
    map.indexFromWorld_ = volume.indexFromWorld();
    map.volume_ = std::move(volume);
    const auto counts = map.voxelCounts();
    for (int label = 1; label < static_cast<int>(counts.size()); ++label) {
        if (counts[static_cast<std::size_t>(label)] > 0)
            map.labels_.push_back(label);
    }
    return map;
}

int LabelMap::labelAtIndex(std::int64_t i, std::int64_t j, std::int64_t k) const {
    const auto& d = volume_.dims();
    if (i < 0 || j < 0 || k < 0 || i >= d.x || j >= d.y || k >= d.z)
        return 0;
    const auto n = static_cast<std::size_t>(volume_.linearIndex(i, j, k));
    return visitVoxels(volume_, [n](auto voxels) { return static_cast<int>(voxels[n]); });
}

int LabelMap::labelAt(const Vec3d& worldMm) const {
    const Vec3d p = indexFromWorld_.apply(worldMm);
    return labelAtIndex(static_cast<std::int64_t>(std::floor(p.x + 0.5)),
                        static_cast<std::int64_t>(std::floor(p.y + 0.5)),
                        static_cast<std::int64_t>(std::floor(p.z + 0.5)));
}

std::vector<std::int64_t> LabelMap::voxelCounts() const {
    auto counts = visitVoxels(volume_, [](auto voxels) { return countLabels(voxels); });
    const auto last = std::find_if(counts.rbegin(), counts.rend(), [](auto c) { return c > 0; });
    counts.resize(static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, counts.rend() - last)));
    return counts;
}

bool overlaps(const VolumeGeometry& a, const VolumeGeometry& b) {
    const Box3 ba = a.worldBounds();
    const Box3 bb = b.worldBounds();
    for (int axis = 0; axis < 3; ++axis) {
        if (ba.upper[axis] <= bb.lower[axis] || bb.upper[axis] <= ba.lower[axis])
            return false;
    }
    return true;
}

}  // namespace lucent::segment
