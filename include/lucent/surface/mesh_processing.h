// Mesh post-processing: Taubin smoothing, decimation (meshoptimizer) and keeping the largest
// connected component.
#pragma once

#include <lucent/core/result.h>
#include <lucent/surface/mesh.h>

#include <cstdint>

namespace lucent::surface {

struct SmoothOptions {
    int iterations = 10;
    double lambda = 0.5;  // shrinking step
    double mu = -0.53;    // inflating step (|mu| > lambda: Taubin's low-pass filter)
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

// Bytes the mesh itself holds (positions, normals, indices).
std::uint64_t meshBytes(const Mesh& mesh);
// An upper estimate of the temporary bytes the steps asked for need on top of the mesh
// (adjacency and double-precision positions for smoothing, meshoptimizer's tables for
// decimation, union-find for the largest component; at least what measureMesh needs), for
// memory budgets.
std::uint64_t processingBytes(const Mesh& mesh, bool largest, bool smooth, bool decimate);

}  // namespace lucent::surface
