#include "render/bricked_voxels.h"

#include <lucent/core/parallel.h>
#include <sys/mman.h>

#include <algorithm>
#include <new>

namespace lucent::render {

namespace {

// Bricks per axis: cells 0 .. n-2 (the SIMD kernels keep a cell's lower corner below the
// last voxel).
Vec3i brickDimsOf(const Vec3i& dims) {
    auto count = [](std::int64_t n) { return (n - 2) / BrickedVoxels::kCells + 1; };
    return {count(dims.x), count(dims.y), count(dims.z)};
}

}  // namespace

bool BrickedVoxels::fits(const Vec3i& dims) {
    if (dims.x < 2 || dims.y < 2 || dims.z < 2)
        return false;
    const Vec3i nb = brickDimsOf(dims);
    return nb.x * nb.y * nb.z * kBrickVoxels < kMaxVoxels;
}

std::uint64_t BrickedVoxels::bytes(const Vec3i& dims) {
    if (!fits(dims))
        return 0;
    const Vec3i nb = brickDimsOf(dims);
    return std::uint64_t(nb.x * nb.y * nb.z) * kBrickVoxels * sizeof(std::uint16_t);
}

std::shared_ptr<const BrickedVoxels> BrickedVoxels::build(const std::uint16_t* data,
                                                          const Vec3i& dims,
                                                          int threads) {
    auto out = std::make_shared<BrickedVoxels>();
    out->source_ = data;
    out->dims_ = dims;
    out->brickDims_ = brickDimsOf(dims);
    const Vec3i nb = out->brickDims_;
    // Not zero-filled (build writes every voxel), and in transparent huge pages where the
    // kernel has them: on 1024^3 the copy is 3.4 GiB, which 4 KiB pages reach through TLB misses.
    const auto count = std::size_t(nb.x * nb.y * nb.z * kBrickVoxels);
    out->data_.reset(new (std::nothrow) std::uint16_t[count]);
    if (!out->data_)
        return nullptr;  // the kernels then read the volume itself
    std::uint16_t* dst = out->data_.get();
#ifdef MADV_HUGEPAGE
    constexpr std::uintptr_t kPage = 4096;
    const auto begin = (reinterpret_cast<std::uintptr_t>(dst) + kPage - 1) & ~(kPage - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(dst + count)) & ~(kPage - 1);
    if (end > begin + (std::uintptr_t(32) << 20))
        ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
    const std::int64_t sy = dims.x, sz = dims.x * dims.y;
    // One task per z-layer of bricks (each writes only its own bricks), reading every source
    // row once, in order, and handing its pieces to the bricks along x.
    parallelFor(
        nb.z,
        [&](std::int64_t bz) {
            for (int lz = 0; lz < kStored; ++lz) {
                const std::int64_t z =
                    std::clamp<std::int64_t>(bz * kCells + lz - 1, 0, dims.z - 1);
                for (std::int64_t by = 0; by < nb.y; ++by) {
                    for (int ly = 0; ly < kStored; ++ly) {
                        const std::int64_t y =
                            std::clamp<std::int64_t>(by * kCells + ly - 1, 0, dims.y - 1);
                        const std::uint16_t* row = data + y * sy + z * sz;
                        std::uint16_t* to = dst + ((bz * nb.y + by) * nb.x) * kBrickVoxels +
                                            (lz * kStored + ly) * kStored;
                        for (std::int64_t bx = 0; bx < nb.x; ++bx, to += kBrickVoxels) {
                            const std::int64_t x0 = bx * kCells - 1;
                            if (x0 >= 0 && x0 + kStored <= dims.x) {
                                std::copy_n(row + x0, kStored, to);
                                continue;
                            }
                            for (int l = 0; l < kStored; ++l)
                                to[l] = row[std::clamp<std::int64_t>(x0 + l, 0, dims.x - 1)];
                        }
                    }
                }
            }
        },
        threads);
    return out;
}

}  // namespace lucent::render
