// Isosurface extraction: marching cubes with a face-consistent case table (ambiguous faces
// resolved by the asymptotic decider), one shared vertex per crossed grid edge, normals from
// the volume gradient. The mesh is crack-free, and closed when the surface does not reach the
// volume's border.
#pragma once

#include <lucent/core/parallel.h>
#include <lucent/core/result.h>
#include <lucent/surface/mesh.h>
#include <lucent/volume/volume.h>

namespace lucent::surface {

struct IsosurfaceOptions {
    double iso = 0;   // physical units (HU for CT); voxels >= iso are inside
    int threads = 0;  // 0 = all cores; output is identical for any count
    bool normals = true;
    ProgressFn progress;  // called from the calling thread only
    // Peak bytes the extraction may allocate (the inside mask, row tables and the mesh, whose
    // triangles exist up to three times over while the layers are merged); 0 = no limit. Checked
    // before the mask, when the vertices are counted (estimating two triangles per vertex) and
    // after every sixteenth of the layers; over it, extraction stops with TooLarge saying how many
    // triangles the mesh would need.
    std::uint64_t maxBytes = 0;
};

// Fails with InvalidArgument when the iso value is not inside (min, max] of the data (no
// surface), the volume has fewer than two voxels along an axis, or the mesh would have more
// than 2^32 - 1 vertices or options.maxBytes (TooLarge). Cancelled through `progress` ->
// ErrorCode::Cancelled.
Result<Mesh> extractIsosurface(const Volume& volume, const IsosurfaceOptions& options);

}  // namespace lucent::surface
