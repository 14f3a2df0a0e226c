// Mesh post-processing: Taubin smoothing, decimation (meshoptimizer) and keeping the largest
// connected component.
#pragma once

#include <lucent/core/result.h>
#include <lucent/surface/mesh.h>

namespace lucent::surface {

struct SmoothOptions {
    int iterations = 10;
    double lambda = 0.5;   // shrinking step
    double mu = -0.53;     // inflating step (|mu| > lambda: Taubin's low-pass filter)
};

// Taubin lambda|mu smoothing with the uniform (umbrella) Laplacian; normals are recomputed
// from the faces afterwards. Deterministic (Jacobi updates).
Result<void> smoothTaubin(Mesh& mesh, const SmoothOptions& options = {});

// Simplifies to about `fraction` (0, 1] of the triangles with meshopt_simplify and drops
// vertices no triangle uses. fraction == 1 leaves the mesh unchanged.
Result<void> decimate(Mesh& mesh, double fraction);

// Keeps the connected component (triangles linked through shared vertices) with the most
// triangles; ties go to the component that appears first.
void keepLargestComponent(Mesh& mesh);

// Drops vertices no triangle references and renumbers the rest in first-use order.
void compactVertices(Mesh& mesh);

}  // namespace lucent::surface
