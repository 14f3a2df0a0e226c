#include <lucent/core/parallel.h>
#include <lucent/surface/mesh_processing.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

namespace lucent::surface {

namespace {

constexpr std::size_t kMaxSmoothIndices = 0xffffffffu / 2;

// Unique neighbours of every vertex (CSR), from the triangles' edges.
struct Adjacency {
    std::vector<std::uint32_t> offsets;
    std::vector<std::uint32_t> neighbours;
};

Adjacency buildAdjacency(const Mesh& mesh) {
    const std::size_t n = mesh.positions.size();
    Adjacency adj;
    adj.offsets.assign(n + 1, 0);
    for (std::uint32_t v : mesh.indices) adj.offsets[v + 1] += 2;
    for (std::size_t v = 0; v < n; ++v) adj.offsets[v + 1] += adj.offsets[v];
    std::vector<std::uint32_t> all(adj.offsets.back());
    std::vector<std::uint32_t> fill(adj.offsets.begin(), adj.offsets.end() - 1);
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t a = mesh.indices[t + std::size_t(e)];
            all[fill[a]++] = mesh.indices[t + std::size_t((e + 1) % 3)];
            all[fill[a]++] = mesh.indices[t + std::size_t((e + 2) % 3)];
        }
    }
    // Sort and deduplicate each vertex's list, compacting in place.
    std::uint32_t write = 0;
    std::vector<std::uint32_t> newOffsets(n + 1, 0);
    for (std::size_t v = 0; v < n; ++v) {
        auto begin = all.begin() + adj.offsets[v], end = all.begin() + adj.offsets[v + 1];
        std::sort(begin, end);
        end = std::unique(begin, end);
        newOffsets[v] = write;
        for (auto it = begin; it != end; ++it) all[write++] = *it;
    }
    newOffsets[n] = write;
    all.resize(write);
    adj.offsets = std::move(newOffsets);
    adj.neighbours = std::move(all);
    return adj;
}

void laplacianStep(const Adjacency& adj,
                   const std::vector<Vec3d>& in,
                   std::vector<Vec3d>& out,
                   double factor) {
    const std::int64_t n = std::int64_t(in.size());
    const std::int64_t chunk = 65536;
    parallelFor((n + chunk - 1) / chunk, [&](std::int64_t c) {
        const std::int64_t end = std::min(n, (c + 1) * chunk);
        for (std::int64_t v = c * chunk; v < end; ++v) {
            const std::uint32_t b = adj.offsets[std::size_t(v)],
                                e = adj.offsets[std::size_t(v) + 1];
            if (b == e) {
                out[std::size_t(v)] = in[std::size_t(v)];
                continue;
            }
            Vec3d mean{0, 0, 0};
            for (std::uint32_t p = b; p < e; ++p) mean += in[adj.neighbours[p]];
            mean = mean / double(e - b);
            out[std::size_t(v)] = in[std::size_t(v)] + (mean - in[std::size_t(v)]) * factor;
        }
    });
}

}  // namespace

Result<void> smoothTaubin(Mesh& mesh, const SmoothOptions& options) {
    if (options.iterations < 0) {
        return makeError(ErrorCode::InvalidArgument, "smoothing iterations must be >= 0");
    }
    if (!(options.lambda > 0 && options.lambda < 1) ||
        !(options.mu < -options.lambda && options.mu > -1)) {
        return makeError(ErrorCode::InvalidArgument,
                         "Taubin smoothing needs 0 < lambda < 1 and -1 < mu < -lambda");
    }
    if (options.iterations == 0 || mesh.empty())
        return {};
    // The adjacency's 32-bit offsets hold two entries per index; past 2^32 they would wrap.
    if (mesh.indices.size() > kMaxSmoothIndices) {
        return makeError(ErrorCode::TooLarge,
                         "cannot smooth a mesh of " + std::to_string(mesh.triangleCount()) +
                             " triangles; the limit is " + std::to_string(kMaxSmoothIndices / 3) +
                             " (decimate first)");
    }
    const Adjacency adj = buildAdjacency(mesh);
    std::vector<Vec3d> a(mesh.positions.size()), b(mesh.positions.size());
    for (std::size_t v = 0; v < a.size(); ++v) {
        a[v] = {double(mesh.positions[v].x), double(mesh.positions[v].y),
                double(mesh.positions[v].z)};
    }
    for (int it = 0; it < options.iterations; ++it) {
        laplacianStep(adj, a, b, options.lambda);
        laplacianStep(adj, b, a, options.mu);
    }
    for (std::size_t v = 0; v < a.size(); ++v) {
        mesh.positions[v] = {float(a[v].x), float(a[v].y), float(a[v].z)};
    }
    recomputeNormals(mesh);
    return {};
}

Result<void> decimate(Mesh& mesh, double fraction) {
    if (!(fraction > 0 && fraction <= 1)) {
        return makeError(ErrorCode::InvalidArgument,
                         "decimation fraction must be in (0, 1], got " + std::to_string(fraction));
    }
    if (fraction == 1 || mesh.empty())
        return {};
    const std::size_t target = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::llround(double(mesh.triangleCount()) * fraction)));
    std::vector<std::uint32_t> out(mesh.indices.size());
    // The error bound (relative to the mesh extent) is loose on purpose: the requested
    // triangle count decides, and meshoptimizer collapses the cheapest edges first.
    const float targetError = 1.0f;
    float resultError = 0;
    const std::size_t count = meshopt_simplify(
        out.data(), mesh.indices.data(), mesh.indices.size(), &mesh.positions[0].x,
        mesh.positions.size(), sizeof(Vec3f), target * 3, targetError, 0, &resultError);
    out.resize(count);
    mesh.indices = std::move(out);
    compactVertices(mesh);
    return {};
}

void compactVertices(Mesh& mesh) {
    constexpr std::uint32_t kUnused = 0xffffffffu;
    std::vector<std::uint32_t> remap(mesh.positions.size(), kUnused);
    std::uint32_t next = 0;
    for (std::uint32_t& v : mesh.indices) {
        if (remap[v] == kUnused)
            remap[v] = next++;
        v = remap[v];
    }
    std::vector<Vec3f> positions(next), normals(mesh.normals.empty() ? 0 : next);
    for (std::size_t v = 0; v < remap.size(); ++v) {
        if (remap[v] == kUnused)
            continue;
        positions[remap[v]] = mesh.positions[v];
        if (!normals.empty())
            normals[remap[v]] = mesh.normals[v];
    }
    mesh.positions = std::move(positions);
    mesh.normals = std::move(normals);
}

void keepLargestComponent(Mesh& mesh) {
    if (mesh.empty())
        return;
    std::vector<std::uint32_t> parent(mesh.positions.size());
    std::iota(parent.begin(), parent.end(), 0u);
    const auto find = [&](std::uint32_t v) {
        while (parent[v] != v) {
            parent[v] = parent[parent[v]];
            v = parent[v];
        }
        return v;
    };
    const auto unite = [&](std::uint32_t a, std::uint32_t b) {
        a = find(a);
        b = find(b);
        if (a != b)
            parent[std::max(a, b)] = std::min(a, b);
    };
    const std::size_t nTri = mesh.triangleCount();
    for (std::size_t t = 0; t < nTri; ++t) {
        unite(mesh.indices[3 * t], mesh.indices[3 * t + 1]);
        unite(mesh.indices[3 * t], mesh.indices[3 * t + 2]);
    }
    std::vector<std::uint32_t> triangles(mesh.positions.size(), 0);
    for (std::size_t t = 0; t < nTri; ++t) ++triangles[find(mesh.indices[3 * t])];
    // Roots are the smallest vertex of each component; the first maximum wins ties, which
    // is the component whose lowest-numbered vertex comes first.
    const std::uint32_t best =
        std::uint32_t(std::max_element(triangles.begin(), triangles.end()) - triangles.begin());
    std::size_t write = 0;
    for (std::size_t t = 0; t < nTri; ++t) {
        if (find(mesh.indices[3 * t]) != best)
            continue;
        for (int c = 0; c < 3; ++c) mesh.indices[write++] = mesh.indices[3 * t + std::size_t(c)];
    }
    mesh.indices.resize(write);
    compactVertices(mesh);
}

std::uint64_t meshBytes(const Mesh& mesh) {
    return std::uint64_t(mesh.positions.size() + mesh.normals.size()) * sizeof(Vec3f) +
           std::uint64_t(mesh.indices.size()) * sizeof(std::uint32_t);
}

std::uint64_t processingBytes(const Mesh& mesh, bool largest, bool smooth, bool decimate) {
    const std::uint64_t v = mesh.positions.size(), i = mesh.indices.size();
    // measureMesh's directed-edge lists (every `lucent surface` run measures its mesh).
    std::uint64_t need = 8 * v + 4 * i;
    // Parent and per-vertex triangle counts, then compactVertices' remap and new arrays.
    if (largest)
        need = std::max(need, 8 * v + 28 * v);
    // buildAdjacency: two neighbour entries per index, offsets, fill, new offsets; two Vec3d
    // arrays; then recomputeNormals' accumulators.
    if (smooth)
        need = std::max(need, 8 * i + 12 * v + 48 * v);
    // The output indices, meshoptimizer's per-vertex tables (quadrics, remaps, positions) and
    // per-edge collapse lists, then compactVertices.
    if (decimate)
        need = std::max(need, 4 * i + 96 * v + 40 * i);
    return need;
}

}  // namespace lucent::surface
