// LabelMap: a segmentation stored as an integer volume whose values are labels (0 = none), in
// its own grid. Other grids look labels up by world position (nearest voxel), so a label map
// never has to share the anatomy's spacing, origin or direction.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <filesystem>
#include <vector>

namespace lucent::segment {

// Labels are the integers 0 ... kMaxLabel; 0 is background.
inline constexpr int kMaxLabel = 65535;

class LabelMap {
public:
    LabelMap() = default;

    // Takes a volume read from a label file. Refuses (InvalidFormat) values that are not
    // integers in [0, kMaxLabel], naming `source` and the first offending voxel.
    static Result<LabelMap> fromVolume(Volume volume, const std::filesystem::path& source = {});

    const Volume& volume() const { return volume_; }
    const VolumeGeometry& geometry() const { return volume_.geometry(); }

    // The labels that occur, ascending, without 0.
    const std::vector<int>& labels() const { return labels_; }

    // Label of voxel (i, j, k); 0 outside the grid.
    int labelAtIndex(std::int64_t i, std::int64_t j, std::int64_t k) const;
    // Label of the voxel nearest to a world (LPS mm) position; 0 outside the grid.
    int labelAt(const Vec3d& worldMm) const;

    // Voxel counts per label over the label map's own grid, indexed by label value (size
    // labels().back() + 1; entry 0 counts the background).
    std::vector<std::int64_t> voxelCounts() const;

private:
    Volume volume_;
    Affine3 indexFromWorld_;
    std::vector<int> labels_;
};

// Whether the world bounds of two grids intersect (a label map that does not overlap the
// anatomy is a user mistake worth a warning).
bool overlaps(const VolumeGeometry& a, const VolumeGeometry& b);

}  // namespace lucent::segment
