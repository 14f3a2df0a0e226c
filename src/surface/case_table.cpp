// Generates the marching-cubes table instead of transcribing one.
//
// For every corner sign pattern and every choice on its ambiguous faces:
// 1. On each of the six faces, connect the edge crossings with segments. A face with two
//    crossings has one segment; a face with four (inside corners diagonal) either cuts off
//    its two inside corners ("separated") or its two outside corners ("joined"). The choice
//    depends only on the face's own four values, so the two cells sharing a face always draw
//    the same segments: the mesh has no cracks.
// 2. Orient every segment so that, with g the in-face direction from inside to outside and
//    n the face's outward normal, the segment runs along g x n. Following the segments gives
//    closed loops whose right-hand normal points from inside (high) to outside (low values).
// 3. Triangulate each loop without any diagonal between two crossings on a common face: such
//    a diagonal could also be drawn by the neighbouring cell, and that edge would then have
//    four triangles. Every mesh edge is then a face segment (one triangle on each side) or a
//    diagonal inside one cell (two triangles of the same loop), so the mesh is a closed
//    2-manifold wherever the surface stays inside the grid. Loops around a tunnel (joined
//    ambiguous faces) have no such triangulation; they get a vertex at their centre and a
//    fan around it instead, as marching cubes 33 does for its interior cases.
#include "case_table.h"

#include <lucent/core/check.h>
#include <lucent/core/math.h>

#include <functional>
#include <optional>

namespace lucent::surface::detail {

namespace {

struct Face {
    std::array<int, 4> corners;  // cyclic
    Vec3d normal;                // outward
};

const std::array<Face, 6> kFaces{{{{0, 2, 6, 4}, {-1, 0, 0}},
                                  {{1, 3, 7, 5}, {1, 0, 0}},
                                  {{0, 1, 5, 4}, {0, -1, 0}},
                                  {{2, 3, 7, 6}, {0, 1, 0}},
                                  {{0, 1, 3, 2}, {0, 0, -1}},
                                  {{4, 5, 7, 6}, {0, 0, 1}}}};

Vec3d cornerPos(int c) {
    return {double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)};
}

int edgeOf(int a, int b) {
    for (int e = 0; e < 12; ++e) {
        if ((kEdgeCorners[e][0] == a && kEdgeCorners[e][1] == b) ||
            (kEdgeCorners[e][0] == b && kEdgeCorners[e][1] == a)) {
            return e;
        }
    }
    LUCENT_CHECK(false);
    return -1;
}

Vec3d edgeMid(int e) {
    return (cornerPos(kEdgeCorners[e][0]) + cornerPos(kEdgeCorners[e][1])) * 0.5;
}

bool edgeOnFace(int e, const Face& f) {
    int hits = 0;
    for (int c : f.corners) hits += (c == kEdgeCorners[e][0] || c == kEdgeCorners[e][1]) ? 1 : 0;
    return hits == 2;
}

bool shareFace(int a, int b) {
    for (const Face& f : kFaces) {
        if (edgeOnFace(a, f) && edgeOnFace(b, f))
            return true;
    }
    return false;
}

// Adds segment p-q oriented along g x n.
void addSegment(std::array<int, 12>& next, int p, int q, const Vec3d& g, const Vec3d& n) {
    const Vec3d t = cross(g, n);
    if (dot(edgeMid(q) - edgeMid(p), t) < 0)
        std::swap(p, q);
    LUCENT_CHECK(next[p] < 0);
    next[p] = q;
}

// Triangulates loop[i..j] (i-j a loop edge or allowed diagonal) with triangles (i, k, j).
bool triangulate(const std::vector<int>& loop,
                 int i,
                 int j,
                 std::vector<std::array<std::uint8_t, 3>>& out) {
    if (j - i < 2)
        return true;
    const std::size_t mark = out.size();
    for (int k = j - 1; k > i; --k) {
        const bool ikOk = k == i + 1 || !shareFace(loop[i], loop[k]);
        const bool kjOk = j == k + 1 || !shareFace(loop[k], loop[j]);
        if (!ikOk || !kjOk)
            continue;
        out.push_back({std::uint8_t(loop[i]), std::uint8_t(loop[k]), std::uint8_t(loop[j])});
        if (triangulate(loop, i, k, out) && triangulate(loop, k, j, out))
            return true;
        out.resize(mark);
    }
    return false;
}

void buildSubCase(int caseIndex, const CellCase& cell, unsigned joinBits, CaseTable& table) {
    const auto inside = [&](int c) { return ((caseIndex >> c) & 1) != 0; };
    std::array<int, 12> next;
    next.fill(-1);
    for (const Face& f : kFaces) {
        std::array<int, 4> crossing{};  // edge between corners[m] and corners[m+1], or -1
        int count = 0;
        for (int m = 0; m < 4; ++m) {
            const int a = f.corners[m], b = f.corners[(m + 1) % 4];
            crossing[m] = inside(a) != inside(b) ? edgeOf(a, b) : -1;
            count += crossing[m] >= 0 ? 1 : 0;
        }
        if (count == 2) {
            Vec3d in{0, 0, 0}, outside{0, 0, 0};
            int nIn = 0;
            for (int c : f.corners) {
                if (inside(c)) {
                    in += cornerPos(c);
                    ++nIn;
                } else {
                    outside += cornerPos(c);
                }
            }
            const Vec3d g = outside / double(4 - nIn) - in / double(nIn);
            int p = -1, q = -1;
            for (int m = 0; m < 4; ++m) {
                if (crossing[m] < 0)
                    continue;
                (p < 0 ? p : q) = crossing[m];
            }
            addSegment(next, p, q, g, f.normal);
        } else if (count == 4) {
            // Find this face among the case's ambiguous faces to read its choice.
            bool joined = false;
            bool found = false;
            for (int a = 0; a < cell.ambiguousCount; ++a) {
                const auto& amb = cell.ambiguous[a];
                int match = 0;
                for (int c : amb.corners) {
                    for (int fc : f.corners) match += c == fc ? 1 : 0;
                }
                if (match == 4) {
                    joined = ((joinBits >> a) & 1) != 0;
                    found = true;
                }
            }
            LUCENT_CHECK(found);
            // Cut off each corner of the kind that stays separated.
            for (int m = 0; m < 4; ++m) {
                const int c = f.corners[m];
                if (inside(c) == joined)
                    continue;  // joined: cut off outside corners
                const int p = crossing[(m + 3) % 4], q = crossing[m];
                const Vec3d mid = (edgeMid(p) + edgeMid(q)) * 0.5;
                const Vec3d g = inside(c) ? mid - cornerPos(c) : cornerPos(c) - mid;
                addSegment(next, p, q, g, f.normal);
            }
        }
    }
    SubCase sub;
    sub.firstTriangle = static_cast<std::uint32_t>(table.triangles.size());
    sub.firstCentre = static_cast<std::uint32_t>(table.centres.size());
    std::array<bool, 12> used{};
    for (int start = 0; start < 12; ++start) {
        if (next[start] < 0 || used[start])
            continue;
        std::vector<int> loop;
        int e = start;
        while (!used[e]) {
            used[e] = true;
            loop.push_back(e);
            e = next[e];
            LUCENT_CHECK(e >= 0);
        }
        LUCENT_CHECK(e == start);
        LUCENT_CHECK(loop.size() >= 3);
        const bool ok = triangulate(loop, 0, int(loop.size()) - 1, table.triangles);
        if (!ok) {
            // A fan around a new vertex in the cell: its spokes belong to this cell alone.
            CentreLoop centre;
            for (int v : loop) centre.edges[centre.size++] = std::uint8_t(v);
            const auto c = std::uint8_t(kCentre + sub.centreCount++);
            for (std::size_t m = 0; m < loop.size(); ++m) {
                table.triangles.push_back(
                    {c, std::uint8_t(loop[m]), std::uint8_t(loop[(m + 1) % loop.size()])});
            }
            table.centres.push_back(centre);
            LUCENT_CHECK(sub.centreCount <= 4);
        }
    }
    sub.triangleCount = static_cast<std::uint8_t>(table.triangles.size() - sub.firstTriangle);
    table.subCases.push_back(sub);
}

CaseTable buildTable() {
    CaseTable table;
    for (int caseIndex = 0; caseIndex < 256; ++caseIndex) {
        CellCase& cell = table.cases[caseIndex];
        for (const Face& f : kFaces) {
            const auto in = [&](int m) { return ((caseIndex >> f.corners[m]) & 1) != 0; };
            if (in(0) == in(2) && in(1) == in(3) && in(0) != in(1)) {
                AmbiguousFace amb;
                const int s = in(0) ? 0 : 1;  // rotate so corners[0] is inside
                for (int m = 0; m < 4; ++m) amb.corners[m] = std::uint8_t(f.corners[(m + s) % 4]);
                cell.ambiguous[cell.ambiguousCount++] = amb;
            }
        }
        cell.firstSub = static_cast<std::uint32_t>(table.subCases.size());
        for (unsigned bits = 0; bits < (1u << cell.ambiguousCount); ++bits) {
            buildSubCase(caseIndex, cell, bits, table);
        }
    }
    return table;
}

}  // namespace

const CaseTable& caseTable() {
    static const CaseTable table = buildTable();
    return table;
}

}  // namespace lucent::surface::detail
