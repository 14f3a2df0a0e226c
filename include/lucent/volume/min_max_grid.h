// A coarse grid of voxel-value bounds over bricks of the volume, for empty-space skipping:
// a brick whose [min, max] meets no visible value range of the transfer function contributes
// nothing and rays jump over it (OSPRay/VKL value-range culling).
#pragma once

#include <lucent/core/math.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <vector>

namespace lucent {

class MinMaxGrid {
public:
    static constexpr int kDefaultBrickSize = 8;

    MinMaxGrid() = default;
    // Brick b along axis a covers voxel indices [b*size[a], b*size[a] + size[a]] inclusive: one
    // voxel of overlap, so every trilinear sample at an index position in
    // [b*size, (b+1)*size) only reads voxels inside its brick. nThreads as in parallelFor.
    static MinMaxGrid build(const Volume& volume, const Vec3i& brickSize, int nThreads = 0);
    static MinMaxGrid build(const Volume& volume,
                            int brickSize = kDefaultBrickSize,
                            int nThreads = 0) {
        return build(volume, Vec3i{brickSize, brickSize, brickSize}, nThreads);
    }

    const Vec3i& brickSize() const { return brickSize_; }
    const Vec3i& brickDims() const { return brickDims_; }
    std::int64_t brickCount() const { return brickDims_.x * brickDims_.y * brickDims_.z; }
    std::int64_t brickIndex(std::int64_t bx, std::int64_t by, std::int64_t bz) const {
        return bx + brickDims_.x * (by + brickDims_.y * bz);
    }
    float minValue(std::int64_t brick) const { return min_[static_cast<std::size_t>(brick)]; }
    float maxValue(std::int64_t brick) const { return max_[static_cast<std::size_t>(brick)]; }
    const float* minData() const { return min_.data(); }  // brickCount() entries
    const float* maxData() const { return max_.data(); }
    // The volume this grid was built from (identity check for caches) and its dims.
    const void* source() const { return source_; }
    const Vec3i& volumeDims() const { return volumeDims_; }

private:
    Vec3i brickSize_{kDefaultBrickSize, kDefaultBrickSize, kDefaultBrickSize};
    Vec3i brickDims_{0, 0, 0};
    Vec3i volumeDims_{0, 0, 0};
    const void* source_ = nullptr;
    std::vector<float> min_, max_;
};

}  // namespace lucent
