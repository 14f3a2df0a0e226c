// Mesh: an indexed triangle mesh in LPS world millimetres with per-vertex normals, and the
// metrics `lucent surface` reports (area, enclosed volume, closedness).
#pragma once

#include <lucent/core/math.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lucent::surface {

struct Mesh {
    std::vector<Vec3f> positions;        // world mm (LPS unless converted with toRas)
    std::vector<Vec3f> normals;          // unit, one per position (may be empty)
    std::vector<std::uint32_t> indices;  // three per triangle, counter-clockwise seen from outside

    std::size_t vertexCount() const { return positions.size(); }
    std::size_t triangleCount() const { return indices.size() / 3; }
    bool empty() const { return indices.empty(); }
};

struct MeshMetrics {
    double areaMm2 = 0;
    // Signed volume by the divergence theorem; meaningful only when `closed`.
    double volumeMm3 = 0;
    // Every undirected edge is shared by exactly two triangles.
    bool closed = false;
    // Closed and every directed edge appears once (consistent winding).
    bool consistentlyOriented = false;
    std::int64_t boundaryEdges = 0;     // edges with one triangle
    std::int64_t nonManifoldEdges = 0;  // edges with three or more triangles
};

double surfaceArea(const Mesh& mesh);
// Sum of signed tetrahedron volumes (origin, a, b, c): the enclosed volume of a closed mesh
// whose triangles wind counter-clockwise seen from outside.
double signedVolume(const Mesh& mesh);
MeshMetrics measureMesh(const Mesh& mesh);

// Area-weighted face normals accumulated per vertex (after smoothing moved the vertices).
void recomputeNormals(Mesh& mesh);

// Negates x and y of positions and normals: LPS <-> RAS. A rotation by 180 degrees about z,
// so the winding stays counter-clockwise seen from outside.
void toRas(Mesh& mesh);

}  // namespace lucent::surface
