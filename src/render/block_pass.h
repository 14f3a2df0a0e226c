// Private to the render module: one block of an out-of-core render (out_of_core.cpp). The
// block's volume holds part of a larger one; each ray is cast over the samples of the whole
// volume's lattice that fall in the block's own part (so a sample is taken exactly once, at
// the position the in-memory render takes it), continuing from the pixel's state left by the
// blocks in front.
#pragma once

#include <lucent/core/parallel.h>
#include <lucent/core/result.h>
#include <lucent/render/scene.h>

#include <vector>

#include "render/prepared.h"

namespace lucent::render {

struct BlockPass {
    // The whole volume: its index frame and (cropped) box, which fix each ray's lattice.
    Affine3 indexFromWorld, worldFromIndex;
    Vec3i dims;
    Vec3d boxLower, boxUpper;
    // The whole volume's index of the block volume's voxel (0, 0, 0).
    Vec3d shift;
    // The block owns the samples whose whole-volume index coordinate along `axis` lies in
    // [ownedLower, ownedUpper) (infinite at the volume's ends).
    int axis = 2;
    double ownedLower = 0, ownedUpper = 0;
    // The whole volume's value range (the shading fade-in scales with it).
    double valueSpan = 1;
    // One per output pixel: in, what the blocks in front left; out, with this block added.
    std::vector<PixelOut>* state = nullptr;
};

// Renders one block into block.state (params.downscale must be 1); the result's image is the
// state so far, encoded.
Result<RenderResult> renderBlock(const Scene& scene,
                                 const RenderParams& params,
                                 const BlockPass& block,
                                 const ProgressFn& progress = {});

}  // namespace lucent::render
