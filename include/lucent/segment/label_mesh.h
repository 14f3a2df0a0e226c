// One smooth, closed surface mesh per label: the label's indicator (1 inside, 0 outside) on a
// sub-grid around it, blurred a little and cut at 0.5, so the mesh follows the label's shape
// without the staircase of its voxels; then Taubin smoothing, which keeps the volume.
#pragma once

#include <lucent/core/parallel.h>
#include <lucent/core/result.h>
#include <lucent/segment/label_map.h>
#include <lucent/surface/mesh.h>

#include <cstdint>
#include <map>

namespace lucent::segment {

// Inclusive voxel index bounds of one label.
struct IndexBox {
    Vec3i lower;
    Vec3i upper;
};

// The bounds of every label present (one pass over the map).
std::map<int, IndexBox> labelBoxes(const LabelMap& labels);

struct LabelMeshOptions {
    double blurVoxels = 0.7;    // Gaussian sigma in voxels of the label map, 0 = none (0..4)
    int smoothIterations = 10;  // Taubin iterations (0..10000)
    int threads = 0;
    std::uint64_t maxBytes = 0;  // bound on the sub-grid and the mesh; 0 = none
    ProgressFn progress;
};

// The surface of `label` in world (LPS mm) coordinates; `box` from labelBoxes. InvalidArgument
// for a label that is absent or options out of range; TooLarge over maxBytes.
Result<surface::Mesh> extractLabelMesh(const LabelMap& labels,
                                       int label,
                                       const IndexBox& box,
                                       const LabelMeshOptions& options);

}  // namespace lucent::segment
