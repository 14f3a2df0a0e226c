// Private to the render module: a copy of a 16-bit volume in bricks, for the SIMD kernels.
// Rays step through slices hundreds of KiB apart in the volume's own layout, so neighbouring
// samples of a ray and of neighbouring rays rarely share cache lines; in bricks of 16^3 cells
// they do. Each brick stores its cells' voxels and those the central-difference gradient at
// their corners reads: 19 per axis (one before, two after the 16 cells, clamped at the
// volume's faces), so every voxel a sample needs is in its cell's brick, at fixed offsets.
#pragma once

#include <lucent/core/math.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace lucent::render {

class BrickedVoxels {
public:
    static constexpr int kCells = 16;   // cells per brick and axis (a power of two)
    static constexpr int kShift = 4;    // log2(kCells)
    static constexpr int kStored = 19;  // stored voxels per brick and axis
    static constexpr int kBrickVoxels = kStored * kStored * kStored;

    // Whether a volume of these dims can have a copy: at least 2 voxels per axis and fewer
    // than kMaxVoxels in the copy (the SIMD filter's 32-bit indices, offset by 2^31, reach
    // 2^32 voxels: volumes up to ~2.5 G voxels, 2048 x 2048 x 600). Whether memory allows it
    // is the renderer's choice.
    static constexpr std::int64_t kMaxVoxels = (std::int64_t(1) << 32) - 1;
    static bool fits(const Vec3i& dims);
    // The copy's size for a volume of these dims (0 when it does not fit).
    static std::uint64_t bytes(const Vec3i& dims);
    // data: dims.x * dims.y * dims.z 16-bit voxels (int16 or uint16, copied as bits). Null when
    // the memory for the copy cannot be had.
    static std::shared_ptr<const BrickedVoxels> build(const std::uint16_t* data,
                                                      const Vec3i& dims,
                                                      int threads);

    const std::uint16_t* data() const { return data_.get(); }
    const void* source() const { return source_; }
    const Vec3i& dims() const { return dims_; }
    const Vec3i& brickDims() const { return brickDims_; }

private:
    const void* source_ = nullptr;
    Vec3i dims_{0, 0, 0}, brickDims_{0, 0, 0};
    std::unique_ptr<std::uint16_t[]> data_;  // every voxel written by build
};

}  // namespace lucent::render
