// Marching cubes over a voxel-inside mask, organised like Flying Edges: rows of voxels (j, k)
// are trimmed to the span where anything changes, crossings are counted per row, a prefix sum
// gives every crossed grid edge its vertex number, and vertices and triangles are then
// written without any shared state. Work is split over k layers; the output order is
// (k, j, i) whatever the thread count.
#include <lucent/surface/isosurface.h>
#include <lucent/volume/sampling.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "case_table.h"

namespace lucent::surface {

namespace {

using detail::caseTable;

struct RowInfo {
    std::int32_t first = 0;  // first voxel whose mask differs from voxel 0 (nx if none)
    std::int32_t last = 0;   // last voxel whose mask differs from the last voxel (-1 if none)
    std::uint8_t left = 0;   // mask of voxel 0
    std::uint8_t right = 0;  // mask of the last voxel
};

struct RowCounts {
    std::uint32_t x = 0, y = 0, z = 0;  // crossed edges this row owns (+x, +y, +z of its voxels)
};

// What one k layer of cells adds: triangles, and the centre vertices of tunnel loops (whose
// numbers get kCentreFlag until all edge vertices are numbered).
struct LayerOutput {
    std::vector<std::uint32_t> indices;
    std::vector<Vec3f> centrePositions;
    std::vector<Vec3f> centreNormals;
};
constexpr std::uint32_t kCentreFlag = 0x80000000u;

struct Span {
    std::int64_t lo, hi;  // voxel indices [lo, hi] where rows may differ; empty when lo > hi
};

// Voxels at which rows may differ from each other or vary along x.
template <std::size_t N>
Span spanOf(const std::array<const RowInfo*, N>& rows, std::int64_t nx) {
    std::int64_t lo = rows[0]->first, hi = rows[0]->last;
    bool sameLeft = true, sameRight = true;
    for (std::size_t r = 1; r < N; ++r) {
        lo = std::min<std::int64_t>(lo, rows[r]->first);
        hi = std::max<std::int64_t>(hi, rows[r]->last);
        sameLeft = sameLeft && rows[r]->left == rows[0]->left;
        sameRight = sameRight && rows[r]->right == rows[0]->right;
    }
    if (!sameLeft)
        lo = 0;
    if (!sameRight)
        hi = nx - 1;
    return {lo, hi};
}

std::uint64_t load8(const std::uint8_t* p) {
    std::uint64_t w;
    std::memcpy(&w, p, sizeof w);
    return w;
}

// True if voxels [0, 8] of the four rows all have the same mask (0 or 1).
bool uniform8(const std::uint8_t* a,
              const std::uint8_t* b,
              const std::uint8_t* c,
              const std::uint8_t* d) {
    const std::uint64_t w = load8(a);
    if (w != 0 && w != 0x0101010101010101ull)
        return false;
    return a[8] == a[0] && load8(b) == w && b[8] == a[0] && load8(c) == w && c[8] == a[0] &&
           load8(d) == w && d[8] == a[0];
}

std::uint32_t countDiff(const std::uint8_t* a, const std::uint8_t* b, Span s) {
    std::uint32_t n = 0;
    for (std::int64_t i = s.lo; i <= s.hi; ++i) n += a[i] != b[i] ? 1u : 0u;
    return n;
}

template <class T>
class Extractor {
public:
    Extractor(const Volume& volume, const T* data, const IsosurfaceOptions& options)
        : data_(data),
          nx_(volume.dims().x),
          ny_(volume.dims().y),
          nz_(volume.dims().z),
          iso_(options.iso),
          options_(options),
          worldFromIndex_(volume.worldFromIndex()),
          gradientTransform_(GradientTransform::forGeometry(volume.geometry())) {}

    Result<Mesh> run() {
        const int threads = options_.threads;
        // The mask and the per-row tables come first; refuse before touching them if even
        // they do not fit.
        const std::uint64_t fixedBytes =
            std::uint64_t(nx_ * ny_ * nz_) + std::uint64_t(ny_ * nz_) * kRowBytes;
        if (options_.maxBytes > 0 && fixedBytes > options_.maxBytes)
            return tooLarge(0, 0, fixedBytes);
        mask_.reset(new std::uint8_t[std::size_t(nx_ * ny_ * nz_)]);  // every byte is written
        rows_.resize(std::size_t(ny_ * nz_));
        counts_.resize(rows_.size());
        std::atomic<bool> anyInside{false}, anyOutside{false};
        parallelFor(
            nz_, [&](std::int64_t k) { classifySlice(k, anyInside, anyOutside); }, threads);
        if (!anyInside || !anyOutside)
            return noSurfaceError();
        if (!report(0.15))
            return cancelled();
        parallelFor(
            nz_, [&](std::int64_t k) { countSlice(k); }, threads);
        if (!report(0.25))
            return cancelled();

        // Prefix sum in (k, j) order: the first vertex number of every row.
        rowBase_.resize(rows_.size());
        std::uint64_t total = 0;
        for (std::size_t r = 0; r < rows_.size(); ++r) {
            rowBase_[r] = static_cast<std::uint32_t>(total);
            total += std::uint64_t(counts_[r].x) + counts_[r].y + counts_[r].z;
            if (total >= kCentreFlag) {
                return makeError(ErrorCode::TooLarge,
                                 "isosurface would have more than 2^31 vertices");
            }
        }
        // Marching cubes makes about two triangles per vertex (Euler's formula for a closed
        // surface); refuse now, before any of the mesh exists, when that estimate does not fit.
        const std::uint64_t vertexBytes = total * (options_.normals ? 24 : 12);
        if (options_.maxBytes > 0 &&
            fixedBytes + peakBytes(vertexBytes, 2 * total) > options_.maxBytes) {
            return tooLarge(total, 2 * total, fixedBytes + peakBytes(vertexBytes, 2 * total));
        }
        Mesh mesh;
        // Slack for tunnel centre vertices (rare) so appending them does not reallocate;
        // reserved pages are not touched.
        mesh.positions.reserve(total + total / 32 + 64);
        mesh.positions.resize(total);
        if (options_.normals) {
            mesh.normals.reserve(total + total / 32 + 64);
            mesh.normals.resize(total);
        }
        mesh_ = &mesh;

        // Vertices and triangles per k layer, in chunks so progress is reported in between.
        std::vector<LayerOutput> layers(static_cast<std::size_t>(nz_));
        const std::int64_t chunks = std::min<std::int64_t>(nz_, 16);
        for (std::int64_t c = 0; c < chunks; ++c) {
            const std::int64_t k0 = nz_ * c / chunks, k1 = nz_ * (c + 1) / chunks;
            parallelFor(
                k1 - k0,
                [&](std::int64_t n) {
                    const std::int64_t k = k0 + n;
                    writeVertices(k);
                    if (k + 1 < nz_)
                        writeTriangles(k, layers[std::size_t(k)]);
                },
                threads);
            if (!report(0.25 + 0.7 * double(c + 1) / double(chunks)))
                return cancelled();
            if (options_.maxBytes > 0) {
                // The real count so far, extrapolated over the layers still to come.
                std::uint64_t triangles = 0;
                for (std::int64_t k = 0; k < k1; ++k)
                    triangles += layers[std::size_t(k)].indices.size() / 3;
                const std::uint64_t expected = triangles * std::uint64_t(nz_) / std::uint64_t(k1);
                if (fixedBytes + peakBytes(vertexBytes, triangles) > options_.maxBytes) {
                    return tooLarge(total, expected, fixedBytes + peakBytes(vertexBytes, expected));
                }
            }
        }
        // Merge the layers in k order; centre vertices go after all edge vertices.
        std::size_t indexCount = 0, centreCount = 0;
        for (const auto& layer : layers) {
            indexCount += layer.indices.size();
            centreCount += layer.centrePositions.size();
        }
        if (total + centreCount >= kCentreFlag) {
            return makeError(ErrorCode::TooLarge, "isosurface would have more than 2^31 vertices");
        }
        std::vector<std::size_t> indexStart(layers.size()), centreStart(layers.size());
        std::size_t at = 0, centreAt = total;
        for (std::size_t l = 0; l < layers.size(); ++l) {
            indexStart[l] = at;
            centreStart[l] = centreAt;
            at += layers[l].indices.size();
            centreAt += layers[l].centrePositions.size();
        }
        mesh.indices.resize(indexCount);
        mesh.positions.resize(total + centreCount);
        if (options_.normals)
            mesh.normals.resize(total + centreCount);
        parallelFor(
            std::int64_t(layers.size()),
            [&](std::int64_t l) {
                LayerOutput& layer = layers[std::size_t(l)];
                const auto centreBase = static_cast<std::uint32_t>(centreStart[std::size_t(l)]);
                std::uint32_t* dst = mesh.indices.data() + indexStart[std::size_t(l)];
                for (std::uint32_t id : layer.indices) {
                    *dst++ = (id & kCentreFlag) ? centreBase + (id & ~kCentreFlag) : id;
                }
                std::copy(layer.centrePositions.begin(), layer.centrePositions.end(),
                          mesh.positions.begin() + std::ptrdiff_t(centreBase));
                if (options_.normals) {
                    std::copy(layer.centreNormals.begin(), layer.centreNormals.end(),
                              mesh.normals.begin() + std::ptrdiff_t(centreBase));
                }
                layer = LayerOutput{};
            },
            threads);
        report(1.0);
        return mesh;
    }

private:
    // RowInfo, RowCounts and the row's first vertex number.
    static constexpr std::uint64_t kRowBytes =
        sizeof(RowInfo) + sizeof(RowCounts) + sizeof(std::uint32_t);
    // While the layers are merged their triangles exist twice, in the mesh and in the layers'
    // vectors, whose capacity may be twice their size (measured on a noise volume: 131 MB
    // peak RSS for 1.3 M vertices and 2.9 M triangles, this estimate 137 MB).
    static std::uint64_t peakBytes(std::uint64_t vertexBytes, std::uint64_t triangles) {
        return vertexBytes + 3 * triangles * 12;
    }
    Error tooLarge(std::uint64_t vertices, std::uint64_t triangles, std::uint64_t bytes) const {
        char msg[300];
        if (triangles == 0) {
            std::snprintf(
                msg, sizeof msg,
                "isosurface extraction needs %llu MiB for its voxel mask, over the memory "
                "limit of %llu MiB",
                (unsigned long long)(bytes >> 20), (unsigned long long)(options_.maxBytes >> 20));
            return makeError(ErrorCode::TooLarge, msg);
        }
        std::snprintf(
            msg, sizeof msg,
            "the isosurface would need about %.3g triangles (%.3g vertices) and %llu MiB, over the "
            "memory limit of %llu MiB",
            double(triangles), double(vertices), (unsigned long long)(bytes >> 20),
            (unsigned long long)(options_.maxBytes >> 20));
        return makeError(ErrorCode::TooLarge, msg);
    }
    bool report(double fraction) const { return !options_.progress || options_.progress(fraction); }
    static Error cancelled() {
        return makeError(ErrorCode::Cancelled, "isosurface extraction cancelled");
    }

    std::int64_t rowIndex(std::int64_t j, std::int64_t k) const { return j + ny_ * k; }
    const std::uint8_t* maskRow(std::int64_t j, std::int64_t k) const {
        return mask_.get() + nx_ * rowIndex(j, k);
    }
    double value(std::int64_t i, std::int64_t j, std::int64_t k) const {
        return double(data_[i + nx_ * (j + ny_ * k)]);
    }

    bool inside(T v) const {
        if constexpr (std::is_floating_point_v<T>) {
            return double(v) >= iso_;
        } else {
            return v >= threshold_;
        }
    }

    // Mask of one row; returns how many voxels are inside. Locals only, so the compiler can
    // vectorise it (stores through uint8_t* would otherwise alias the members).
    std::uint32_t classifyRow(const T* src, std::uint8_t* m, std::int64_t nx) const {
        std::uint32_t count = 0;
        if constexpr (std::is_floating_point_v<T>) {
            const double iso = iso_;
            for (std::int64_t i = 0; i < nx; ++i) {
                const std::uint8_t in = double(src[i]) >= iso ? 1 : 0;
                m[i] = in;
                count += in;
            }
        } else {
            const T threshold = threshold_;
            for (std::int64_t i = 0; i < nx; ++i) {
                const std::uint8_t in = src[i] >= threshold ? 1 : 0;
                m[i] = in;
                count += in;
            }
        }
        return count;
    }

    void classifySlice(std::int64_t k,
                       std::atomic<bool>& anyInside,
                       std::atomic<bool>& anyOutside) {
        bool sliceInside = false, sliceOutside = false;
        for (std::int64_t j = 0; j < ny_; ++j) {
            const T* src = data_ + nx_ * rowIndex(j, k);
            std::uint8_t* m = mask_.get() + nx_ * rowIndex(j, k);
            const std::uint32_t insideCount = classifyRow(src, m, nx_);
            sliceInside = sliceInside || insideCount > 0;
            sliceOutside = sliceOutside || insideCount < std::uint32_t(nx_);
            RowInfo& row = rows_[std::size_t(rowIndex(j, k))];
            row.left = m[0];
            row.right = m[nx_ - 1];
            std::int64_t first = nx_, last = -1;
            if (insideCount != 0 && insideCount != std::uint32_t(nx_)) {
                first = 0;
                while (first < nx_ && m[first] == row.left) ++first;
                last = nx_ - 1;
                while (last >= 0 && m[last] == row.right) --last;
            }
            row.first = std::int32_t(first);
            row.last = std::int32_t(last);
        }
        if (sliceInside)
            anyInside = true;
        if (sliceOutside)
            anyOutside = true;
    }

    void countSlice(std::int64_t k) {
        for (std::int64_t j = 0; j < ny_; ++j) {
            const std::int64_t r = rowIndex(j, k);
            const RowInfo& row = rows_[std::size_t(r)];
            const std::uint8_t* m = maskRow(j, k);
            RowCounts& c = counts_[std::size_t(r)];
            c = {};
            if (row.first < nx_) {
                const std::int64_t lo = std::max<std::int64_t>(row.first - 1, 0);
                const std::int64_t hi = std::min<std::int64_t>(row.last, nx_ - 2);
                for (std::int64_t i = lo; i <= hi; ++i) c.x += m[i] != m[i + 1] ? 1u : 0u;
            }
            if (j + 1 < ny_) {
                const std::array<const RowInfo*, 2> pair{&row,
                                                         &rows_[std::size_t(rowIndex(j + 1, k))]};
                c.y = countDiff(m, maskRow(j + 1, k), spanOf(pair, nx_));
            }
            if (k + 1 < nz_) {
                const std::array<const RowInfo*, 2> pair{&row,
                                                         &rows_[std::size_t(rowIndex(j, k + 1))]};
                c.z = countDiff(m, maskRow(j, k + 1), spanOf(pair, nx_));
            }
        }
    }

    // Central differences in index space (one-sided on the border).
    Vec3d gradientIndex(std::int64_t i, std::int64_t j, std::int64_t k) const {
        const std::int64_t sy = nx_, sz = nx_ * ny_;
        const T* p = data_ + i + sy * j + sz * k;
        const auto diff = [p](std::int64_t a, std::int64_t n, std::int64_t stride) {
            if (a > 0 && a + 1 < n)
                return 0.5 * (double(p[stride]) - double(p[-stride]));
            if (a > 0)
                return double(p[0]) - double(p[-stride]);
            return double(p[stride]) - double(p[0]);
        };
        return {diff(i, nx_, 1), diff(j, ny_, sy), diff(k, nz_, sz)};
    }

    // The crossing on the edge from voxel (i, j, k) along `axis`: index position and
    // index-space gradient (interpolated between the edge's ends).
    void crossing(std::int64_t i,
                  std::int64_t j,
                  std::int64_t k,
                  int axis,
                  Vec3d& pIndex,
                  Vec3d& gIndex) const {
        std::int64_t i1 = i, j1 = j, k1 = k;
        (axis == 0 ? i1 : axis == 1 ? j1 : k1) += 1;
        const double v0 = value(i, j, k), v1 = value(i1, j1, k1);
        const double t = std::clamp((iso_ - v0) / (v1 - v0), 0.0, 1.0);
        pIndex = {double(i), double(j), double(k)};
        pIndex[axis] += t;
        if (options_.normals)
            gIndex = gradientIndex(i, j, k) * (1 - t) + gradientIndex(i1, j1, k1) * t;
    }

    static Vec3d mul(const Mat3& m, const Vec3d& v) {
        return {m.m[0][0] * v.x + m.m[0][1] * v.y + m.m[0][2] * v.z,
                m.m[1][0] * v.x + m.m[1][1] * v.y + m.m[1][2] * v.z,
                m.m[2][0] * v.x + m.m[2][1] * v.y + m.m[2][2] * v.z};
    }
    Vec3f worldPosition(const Vec3d& pIndex) const {
        const Vec3d p = mul(worldFromIndex_.linear, pIndex) + worldFromIndex_.translation;
        return {float(p.x), float(p.y), float(p.z)};
    }
    // Outward = towards lower values = against the gradient.
    Vec3f worldNormal(const Vec3d& gIndex) const {
        const Vec3d n = normalize(-mul(gradientTransform_.worldFromIndexGradient, gIndex));
        return {float(n.x), float(n.y), float(n.z)};
    }

    void emitVertex(std::uint32_t id, std::int64_t i, std::int64_t j, std::int64_t k, int axis) {
        Vec3d p, g;
        crossing(i, j, k, axis, p, g);
        mesh_->positions[id] = worldPosition(p);
        if (options_.normals)
            mesh_->normals[id] = worldNormal(g);
    }

    // A centre vertex: the mean of its loop's crossings in cell (i, j, k).
    void emitCentre(const detail::CentreLoop& loop,
                    std::int64_t i,
                    std::int64_t j,
                    std::int64_t k,
                    LayerOutput& out) const {
        Vec3d pSum{0, 0, 0}, gSum{0, 0, 0};
        for (int m = 0; m < loop.size; ++m) {
            const int e = loop.edges[std::size_t(m)];
            const int c = detail::kEdgeCorners[std::size_t(e)][0];
            Vec3d p, g;
            crossing(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1), e / 4, p, g);
            pSum += p;
            gSum += g;
        }
        out.centrePositions.push_back(worldPosition(pSum / double(loop.size)));
        if (options_.normals)
            out.centreNormals.push_back(worldNormal(gSum));
    }

    void writeVertices(std::int64_t k) {
        for (std::int64_t j = 0; j < ny_; ++j) {
            const std::int64_t r = rowIndex(j, k);
            const RowInfo& row = rows_[std::size_t(r)];
            const RowCounts& c = counts_[std::size_t(r)];
            const std::uint8_t* m = maskRow(j, k);
            std::uint32_t id = rowBase_[std::size_t(r)];
            if (c.x > 0) {
                const std::int64_t lo = std::max<std::int64_t>(row.first - 1, 0);
                const std::int64_t hi = std::min<std::int64_t>(row.last, nx_ - 2);
                for (std::int64_t i = lo; i <= hi; ++i) {
                    while (i + 8 <= hi && load8(m + i) == load8(m + i + 1)) i += 8;
                    if (m[i] != m[i + 1])
                        emitVertex(id++, i, j, k, 0);
                }
            }
            if (c.y > 0) {
                const std::uint8_t* m1 = maskRow(j + 1, k);
                const std::array<const RowInfo*, 2> pair{&row,
                                                         &rows_[std::size_t(rowIndex(j + 1, k))]};
                const Span s = spanOf(pair, nx_);
                for (std::int64_t i = s.lo; i <= s.hi; ++i) {
                    while (i + 8 <= s.hi && load8(m + i) == load8(m1 + i)) i += 8;
                    if (m[i] != m1[i])
                        emitVertex(id++, i, j, k, 1);
                }
            }
            if (c.z > 0) {
                const std::uint8_t* m1 = maskRow(j, k + 1);
                const std::array<const RowInfo*, 2> pair{&row,
                                                         &rows_[std::size_t(rowIndex(j, k + 1))]};
                const Span s = spanOf(pair, nx_);
                for (std::int64_t i = s.lo; i <= s.hi; ++i) {
                    while (i + 8 <= s.hi && load8(m + i) == load8(m1 + i)) i += 8;
                    if (m[i] != m1[i])
                        emitVertex(id++, i, j, k, 2);
                }
            }
        }
    }

    void writeTriangles(std::int64_t k, LayerOutput& layer) const {
        std::vector<std::uint32_t>& out = layer.indices;
        // About two triangles per vertex on a smooth surface: reserve once instead of growing.
        std::size_t layerVertices = 0;
        for (std::int64_t j = 0; j < ny_; ++j) {
            const RowCounts& c = counts_[std::size_t(rowIndex(j, k))];
            layerVertices += std::size_t(c.x) + c.y + c.z;
        }
        out.reserve(layerVertices * 6 + 64);
        const auto& table = caseTable();
        for (std::int64_t j = 0; j + 1 < ny_; ++j) {
            const std::array<std::int64_t, 4> r{rowIndex(j, k), rowIndex(j + 1, k),
                                                rowIndex(j, k + 1), rowIndex(j + 1, k + 1)};
            const std::array<const RowInfo*, 4> info{
                &rows_[std::size_t(r[0])], &rows_[std::size_t(r[1])], &rows_[std::size_t(r[2])],
                &rows_[std::size_t(r[3])]};
            const Span s = spanOf(info, nx_);
            if (s.lo > s.hi)
                continue;
            const std::int64_t i0 = std::max<std::int64_t>(s.lo - 1, 0);
            const std::int64_t i1 = std::min<std::int64_t>(s.hi, nx_ - 2);
            const std::uint8_t* m0 = maskRow(j, k);
            const std::uint8_t* m1 = maskRow(j + 1, k);
            const std::uint8_t* m2 = maskRow(j, k + 1);
            const std::uint8_t* m3 = maskRow(j + 1, k + 1);
            // Vertex numbers of the next crossed edge of each kind in the rows involved.
            std::array<std::uint32_t, 4> x;
            for (int q = 0; q < 4; ++q) x[q] = rowBase_[std::size_t(r[q])];
            std::uint32_t y0 = rowBase_[std::size_t(r[0])] + counts_[std::size_t(r[0])].x;
            std::uint32_t y2 = rowBase_[std::size_t(r[2])] + counts_[std::size_t(r[2])].x;
            std::uint32_t z0 = y0 + counts_[std::size_t(r[0])].y;
            std::uint32_t z1 = rowBase_[std::size_t(r[1])] + counts_[std::size_t(r[1])].x +
                               counts_[std::size_t(r[1])].y;
            for (std::int64_t i = i0; i <= i1; ++i) {
                // Skip eight cells at once where all their corners agree (no crossing, so
                // no counter moves).
                while (i + 8 <= i1 && uniform8(m0 + i, m1 + i, m2 + i, m3 + i)) i += 8;
                const unsigned a0 = m0[i], a1 = m0[i + 1], b0 = m1[i], b1 = m1[i + 1];
                const unsigned c0 = m2[i], c1 = m2[i + 1], d0 = m3[i], d1 = m3[i + 1];
                const unsigned cellCase =
                    a0 | a1 << 1 | b0 << 2 | b1 << 3 | c0 << 4 | c1 << 5 | d0 << 6 | d1 << 7;
                // Crossings on this cell's edges that belong to voxel i of each row.
                const unsigned xa = a0 ^ a1, xb = b0 ^ b1, xc = c0 ^ c1, xd = d0 ^ d1;
                const unsigned ya = a0 ^ b0, yc = c0 ^ d0, za = a0 ^ c0, zb = b0 ^ d0;
                if (cellCase != 0 && cellCase != 255) {
                    std::array<std::uint32_t, 12 + 4> e;
                    e[0] = x[0];
                    e[1] = x[1];
                    e[2] = x[2];
                    e[3] = x[3];
                    e[4] = y0;
                    e[5] = y0 + ya;
                    e[6] = y2;
                    e[7] = y2 + yc;
                    e[8] = z0;
                    e[9] = z0 + za;
                    e[10] = z1;
                    e[11] = z1 + zb;
                    const detail::CellCase& cell = table.cases[cellCase];
                    unsigned sub = 0;
                    for (int a = 0; a < cell.ambiguousCount; ++a) {
                        const auto& corners = cell.ambiguous[a].corners;
                        const auto f = [&](int c) {
                            return value(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)) -
                                   iso_;
                        };
                        if (f(corners[0]) * f(corners[2]) >= f(corners[1]) * f(corners[3]))
                            sub |= 1u << a;
                    }
                    const detail::SubCase& sc = table.subCases[cell.firstSub + sub];
                    for (int c = 0; c < sc.centreCount; ++c) {
                        e[std::size_t(detail::kCentre + c)] =
                            kCentreFlag | static_cast<std::uint32_t>(layer.centrePositions.size());
                        emitCentre(table.centres[sc.firstCentre + std::uint32_t(c)], i, j, k,
                                   layer);
                    }
                    for (int t = 0; t < sc.triangleCount; ++t) {
                        const auto& tri = table.triangles[sc.firstTriangle + std::uint32_t(t)];
                        out.push_back(e[tri[0]]);
                        out.push_back(e[tri[1]]);
                        out.push_back(e[tri[2]]);
                    }
                }
                x[0] += xa;
                x[1] += xb;
                x[2] += xc;
                x[3] += xd;
                y0 += ya;
                y2 += yc;
                z0 += za;
                z1 += zb;
            }
        }
    }

    const T* data_;
    std::int64_t nx_, ny_, nz_;
    double iso_;
    T threshold_{};
    const IsosurfaceOptions& options_;
    Affine3 worldFromIndex_;
    GradientTransform gradientTransform_;
    std::unique_ptr<std::uint8_t[]> mask_;
    std::vector<RowInfo> rows_;
    std::vector<RowCounts> counts_;
    std::vector<std::uint32_t> rowBase_;
    Mesh* mesh_ = nullptr;

public:
    Error noSurfaceError() const;

    void setThreshold() {
        if constexpr (!std::is_floating_point_v<T>) {
            // v >= iso  <=>  v >= ceil(iso) for integers; iso is inside the type's range here.
            const double c = std::ceil(iso_);
            const double lo = double(std::numeric_limits<T>::lowest());
            const double hi = double(std::numeric_limits<T>::max());
            threshold_ = static_cast<T>(std::clamp(c, lo, hi));
        }
    }
};

template <class T>
Error Extractor<T>::noSurfaceError() const {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::int64_t n = 0; n < nx_ * ny_ * nz_; ++n) {
        const double v = double(data_[n]);
        if (std::isnan(v))
            continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    char text[200];
    std::snprintf(text, sizeof text, "iso value %g is outside the data range (%g, %g]: no surface",
                  iso_, lo, hi);
    return makeError(ErrorCode::InvalidArgument, text);
}

}  // namespace

Result<Mesh> extractIsosurface(const Volume& volume, const IsosurfaceOptions& options) {
    const Vec3i d = volume.dims();
    if (d.x < 2 || d.y < 2 || d.z < 2) {
        return makeError(ErrorCode::InvalidArgument,
                         "isosurface needs at least 2 voxels along every axis, got " +
                             std::to_string(d.x) + "x" + std::to_string(d.y) + "x" +
                             std::to_string(d.z));
    }
    if (d.x > std::numeric_limits<std::int32_t>::max() - 2) {
        return makeError(ErrorCode::TooLarge, "volume rows are too long for isosurface extraction");
    }
    if (!std::isfinite(options.iso)) {
        return makeError(ErrorCode::InvalidArgument, "iso value must be finite");
    }
    if (volume.bytes().size() != std::size_t(volume.voxelCount()) * bytesPerVoxel(volume.type())) {
        return makeError(ErrorCode::InvalidArgument, "volume has no voxel data");
    }
    return visitVoxels(volume, [&](auto voxels) -> Result<Mesh> {
        using T = std::remove_const_t<typename decltype(voxels)::element_type>;
        if constexpr (!std::is_floating_point_v<T>) {
            // Outside the type's range there is no crossing at all.
            if (options.iso <= double(std::numeric_limits<T>::lowest()) ||
                options.iso > double(std::numeric_limits<T>::max())) {
                return Extractor<T>(volume, voxels.data(), options).noSurfaceError();
            }
        }
        Extractor<T> e(volume, voxels.data(), options);
        e.setThreshold();
        return e.run();
    });
}

}  // namespace lucent::surface
