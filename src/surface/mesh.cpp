#include <lucent/surface/mesh.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace lucent::surface {

namespace {

Vec3d toD(const Vec3f& v) {
    return {double(v.x), double(v.y), double(v.z)};
}

}  // namespace

double surfaceArea(const Mesh& mesh) {
    double area = 0;
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const Vec3d a = toD(mesh.positions[mesh.indices[t]]);
        const Vec3d b = toD(mesh.positions[mesh.indices[t + 1]]);
        const Vec3d c = toD(mesh.positions[mesh.indices[t + 2]]);
        area += 0.5 * length(cross(b - a, c - a));
    }
    return area;
}

double signedVolume(const Mesh& mesh) {
    if (mesh.positions.empty())
        return 0;
    // Tetrahedra from a point near the mesh (its first vertex) keep the sum well conditioned
    // for meshes far from the world origin (CT tables sit hundreds of mm away).
    const Vec3d o = toD(mesh.positions[0]);
    double volume = 0;
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const Vec3d a = toD(mesh.positions[mesh.indices[t]]) - o;
        const Vec3d b = toD(mesh.positions[mesh.indices[t + 1]]) - o;
        const Vec3d c = toD(mesh.positions[mesh.indices[t + 2]]) - o;
        volume += dot(a, cross(b, c));
    }
    return volume / 6.0;
}

namespace {

// Edge counts of measureMesh; Offset holds positions in the directed-edge list (one entry per
// index), 32 bits unless there are more than 2^32 - 1 indices.
template <class Offset>
void countEdges(const Mesh& mesh, MeshMetrics& m) {
    const std::size_t n = mesh.positions.size();
    // Directed edges a -> b grouped by a (CSR).
    std::vector<Offset> offsets(n + 1, 0);
    for (std::uint32_t v : mesh.indices) ++offsets[v + 1];
    for (std::size_t v = 0; v < n; ++v) offsets[v + 1] += offsets[v];
    std::vector<std::uint32_t> targets(mesh.indices.size());
    std::vector<Offset> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t a = mesh.indices[t + std::size_t(e)];
            const std::uint32_t b = mesh.indices[t + std::size_t((e + 1) % 3)];
            targets[fill[a]++] = b;
        }
    }
    for (std::size_t v = 0; v < n; ++v) {
        std::sort(targets.begin() + offsets[v], targets.begin() + offsets[v + 1]);
    }
    const auto countOf = [&](std::uint32_t from, std::uint32_t to) {
        const auto begin = targets.begin() + offsets[from],
                   end = targets.begin() + offsets[from + 1];
        const auto range = std::equal_range(begin, end, to);
        return std::int64_t(range.second - range.first);
    };
    bool oriented = true;
    for (std::uint32_t a = 0; a < n; ++a) {
        for (Offset p = offsets[a]; p < offsets[a + 1];) {
            const std::uint32_t b = targets[p];
            Offset q = p;
            while (q < offsets[a + 1] && targets[q] == b) ++q;
            const auto forward = std::int64_t(q - p);
            p = q;
            const std::int64_t reverse = countOf(b, a);
            if (forward != 1 || reverse != 1)
                oriented = false;
            if (a > b && reverse > 0)
                continue;  // counted from b
            const std::int64_t total = forward + reverse;
            if (total == 1)
                ++m.boundaryEdges;
            if (total > 2)
                ++m.nonManifoldEdges;
        }
    }
    m.closed = !mesh.indices.empty() && m.boundaryEdges == 0 && m.nonManifoldEdges == 0;
    m.consistentlyOriented = m.closed && oriented;
}

}  // namespace

MeshMetrics measureMesh(const Mesh& mesh) {
    MeshMetrics m;
    m.areaMm2 = surfaceArea(mesh);
    m.volumeMm3 = signedVolume(mesh);
    if (mesh.indices.size() <= 0xffffffffu) {
        countEdges<std::uint32_t>(mesh, m);
    } else {
        countEdges<std::uint64_t>(mesh, m);
    }
    return m;
}

void recomputeNormals(Mesh& mesh) {
    std::vector<Vec3d> sum(mesh.positions.size(), Vec3d{0, 0, 0});
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1],
                            i2 = mesh.indices[t + 2];
        const Vec3d a = toD(mesh.positions[i0]);
        const Vec3d n = cross(toD(mesh.positions[i1]) - a, toD(mesh.positions[i2]) - a);
        sum[i0] += n;
        sum[i1] += n;
        sum[i2] += n;
    }
    mesh.normals.resize(mesh.positions.size());
    for (std::size_t v = 0; v < sum.size(); ++v) {
        const Vec3d n = normalize(sum[v]);
        mesh.normals[v] = {float(n.x), float(n.y), float(n.z)};
    }
}

void toRas(Mesh& mesh) {
    for (Vec3f& p : mesh.positions) {
        p.x = -p.x;
        p.y = -p.y;
    }
    for (Vec3f& n : mesh.normals) {
        n.x = -n.x;
        n.y = -n.y;
    }
}

}  // namespace lucent::surface
