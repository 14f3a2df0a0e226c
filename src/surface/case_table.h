// The marching-cubes case table, generated at startup from a face-consistent rule (see
// case_table.cpp). Internal to the surface module.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace lucent::surface::detail {

// Corner c of a cell sits at (c & 1, (c >> 1) & 1, (c >> 2) & 1) in index units.
// Edges 0-3 run along x, 4-7 along y, 8-11 along z.
inline constexpr std::array<std::array<int, 2>, 12> kEdgeCorners{{{0, 1},
                                                                  {2, 3},
                                                                  {4, 5},
                                                                  {6, 7},
                                                                  {0, 2},
                                                                  {1, 3},
                                                                  {4, 6},
                                                                  {5, 7},
                                                                  {0, 4},
                                                                  {1, 5},
                                                                  {2, 6},
                                                                  {3, 7}}};

struct AmbiguousFace {
    // Corners in cyclic order, c[0] and c[2] inside: the face joins its inside corners
    // (asymptotic decider) when f(c0) * f(c2) >= f(c1) * f(c3), with f = value - iso.
    std::array<std::uint8_t, 4> corners{};
};

struct CellCase {
    std::uint8_t ambiguousCount = 0;
    std::array<AmbiguousFace, 6> ambiguous{};
    // Sub-case s (bit a = ambiguous face a joins) is entry firstSub + s of subCases.
    std::uint32_t firstSub = 0;
};

// Triangle corners are edge numbers 0-11, or kCentre + c for the c-th centre vertex: the
// mean of a loop that has no triangulation free of face diagonals (tunnel configurations).
inline constexpr std::uint8_t kCentre = 12;

struct CentreLoop {
    std::array<std::uint8_t, 12> edges{};
    std::uint8_t size = 0;
};

struct SubCase {
    std::uint32_t firstTriangle = 0;  // into triangles
    std::uint8_t triangleCount = 0;
    std::uint8_t centreCount = 0;
    std::uint32_t firstCentre = 0;  // into centres
};

struct CaseTable {
    std::array<CellCase, 256> cases{};
    std::vector<SubCase> subCases;
    std::vector<std::array<std::uint8_t, 3>> triangles;  // CCW seen from outside
    std::vector<CentreLoop> centres;
};

// Built once, thread-safe (function-local static).
const CaseTable& caseTable();

}  // namespace lucent::surface::detail
