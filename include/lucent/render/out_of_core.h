// Out-of-core rendering: a volume larger than memory (an OME-Zarr level) rendered in slabs,
// one in memory at a time. The slabs are cut across an axis along which every ray runs the
// same way (the eye lies outside the volume's extent on it), so visiting them near to far
// visits each ray's samples in order: each ray takes the whole volume's sample lattice
// (the samples an in-memory render takes), each sample in the one slab that owns it, and
// carries its colour and opacity from slab to slab (early termination included). The slabs
// overlap by a few voxels so that interpolation and gradients at their faces read the same
// voxels as in memory. Images equal the in-memory render's within float rounding
// (docs/PERFORMANCE.md, "Out-of-core OME-Zarr").
#pragma once

#include <lucent/core/result.h>
#include <lucent/render/render_options.h>
#include <lucent/render/scene.h>
#include <lucent/volume/volume.h>

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace lucent::render {

// The volume, read in parts: reads voxels [lower, upper) as a volume whose voxel (0, 0, 0)
// is the volume's voxel `lower` (same spacing and direction), allocating at most maxBytes.
struct BlockSource {
    VolumeGeometry geometry;
    VoxelType type = VoxelType::Int16;
    Vec3i alignment{1, 1, 1};              // slab faces fall on multiples of these (chunks)
    std::uint64_t readOverheadBytes = 0;   // what a read holds besides the volume
    std::optional<ValueRange> valueRange;  // the whole volume's, when known (shading fade-in)
    std::function<Result<Volume>(const Vec3i& lower, const Vec3i& upper, std::uint64_t maxBytes)>
        read;
};

// cameraFor (render_options.h) for a volume's geometry alone: the camera of a volume that is
// never in memory whole.
Camera cameraFor(const VolumeGeometry& geometry,
                 const RenderOptions& options,
                 double extraAzimuthDeg = 0);

struct OutOfCorePlan {
    int axis = 2;     // the slabs are cut across this axis (0 x, 1 y, 2 z)
    int overlap = 0;  // voxels each slab reads beyond its own on either side
    // The (cropped) box's voxels [ownLower, ownUpper), and what the reads cover: those with
    // the overlap around them, within the volume.
    Vec3i ownLower{0, 0, 0}, ownUpper{0, 0, 0};
    Vec3i readLower{0, 0, 0}, readUpper{0, 0, 0};
    // Each slab's own voxels [first, last) along the axis, near to far.
    std::vector<std::array<std::int64_t, 2>> slabs;
    std::uint64_t blockBytes = 0;  // the largest slab in memory (with its overlap)
    std::uint64_t peakBytes = 0;   // that plus the pixel state and the read's buffers
};

// The slabs for a budget. `scene` is as buildScene made it, its camera, crop, clip planes,
// mode and appearance for the whole volume (its volume may be any stand-in, e.g. the coarsest
// level: it is not read). Fails (InvalidArgument) when the budget is smaller than one slab
// one voxel thick, or the eye is inside the volume; (Unsupported) for what out-of-core
// renders do not draw: the average mode, orthogonal planes, segments, overlays.
Result<OutOfCorePlan> planOutOfCore(const BlockSource& source,
                                    const Scene& scene,
                                    const RenderParams& params,
                                    std::uint64_t budgetBytes);

struct OutOfCoreProgress {
    int block = 0;           // the slab about to be read (0-based)
    int blocks = 0;          // of this many
    bool rendering = false;  // false: reading it; true: rendering it
};

// Renders scene (see planOutOfCore) from the source's slabs within the budget. progress
// (may be empty) hears of each slab; returning false cancels (Cancelled).
Result<RenderResult> renderOutOfCore(
    const BlockSource& source,
    const Scene& scene,
    const RenderParams& params,
    std::uint64_t budgetBytes,
    const std::function<bool(const OutOfCoreProgress&)>& progress = {});

// Renders several frames (one scene and params each, as for renderOutOfCore) out of core:
// consecutive frames that cut the volume into the same slabs in the same order (a turntable's
// neighbouring views) are drawn together, each slab read once for all of them, as many frames
// at a time as a quarter of the budget holds the pixel states of. frameDone(index, result)
// receives the frames in order (its failure stops the render); progress hears of each slab.
Result<void> renderOutOfCoreFrames(
    const BlockSource& source,
    const std::vector<Scene>& scenes,
    const std::vector<RenderParams>& params,
    std::uint64_t budgetBytes,
    const std::function<Result<void>(int, RenderResult&&)>& frameDone,
    const std::function<bool(const OutOfCoreProgress&)>& progress = {});

}  // namespace lucent::render
