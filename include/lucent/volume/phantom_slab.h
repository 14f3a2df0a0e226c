// Part of the head phantom (phantom.h), for phantoms larger than memory written slab by slab.
#pragma once

#include <lucent/core/result.h>
#include <lucent/volume/phantom.h>

#include <cstdint>

namespace lucent {

// Slices [z0, z1) of makeHeadPhantom(options), the same voxels, as a volume whose voxel
// (0, 0, 0) is the phantom's (0, 0, z0). No memory limit beyond the slab's own size.
Result<Volume> makeHeadPhantomSlab(const HeadPhantomOptions& options,
                                   std::int64_t z0,
                                   std::int64_t z1);

}  // namespace lucent
