// The two-level brick walk (brick_walk.h) against a one-level walk over every brick: with
// random rays and random coarse cells skipped, BrickWalk yields exactly the bricks of the
// kept coarse cells, in ray order, over the same ray parameters (the walk goes on across
// kept coarse cells instead of starting again there, issue 16).
#include "render/brick_walk.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

namespace lucent::render {
namespace {

struct Brick {
    std::int64_t cell;
    double tIn, tOut;
};

TEST(BrickWalk, MatchesTheOneLevelWalkOverTheKeptCoarseCells) {
    constexpr int kMacro = 4;
    const Vec3i nb{19, 13, 9};  // not multiples of kMacro: partial coarse cells at the ends
    const Vec3i nm{(nb.x + kMacro - 1) / kMacro, (nb.y + kMacro - 1) / kMacro,
                   (nb.z + kMacro - 1) / kMacro};
    WalkLevel bricks, macro;
    const double edge[3] = {8, 8, 4}, macroEdge[3] = {32, 32, 16};
    bricks.set(edge);
    macro.set(macroEdge);
    std::mt19937 rng(16);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::int64_t walks = 0, keptCells = 0;
    for (int trial = 0; trial < 400; ++trial) {
        std::vector<std::uint8_t> skipped(std::size_t(nm.x * nm.y * nm.z));
        const double skipShare = (trial % 4) * 0.25;
        for (auto& s : skipped) s = unit(rng) < skipShare;
        // A ray between two points inside the grid's box (index space).
        const double size[3] = {double(nb.x) * 8, double(nb.y) * 8, double(nb.z) * 4};
        Vec3d a, b;
        for (int k = 0; k < 3; ++k) {
            a[k] = unit(rng) * size[k];
            b[k] = unit(rng) * size[k];
        }
        if (trial % 7 == 0)
            b.y = a.y;  // one axis without motion
        const Vec3d d = b - a;
        const double len = length(d);
        WalkRay ray;
        ray.o = a;
        ray.d = d / len;
        for (int k = 0; k < 3; ++k) ray.invD[k] = ray.d[k] != 0 ? 1.0 / ray.d[k] : 0.0;

        // The reference: every brick along the ray, those in skipped coarse cells left out.
        std::vector<Brick> expected;
        const std::int64_t n[3] = {nb.x, nb.y, nb.z};
        const std::int64_t zero[3] = {0, 0, 0}, hi[3] = {n[0] - 1, n[1] - 1, n[2] - 1};
        CellWalk all(ray, bricks, n, zero, hi, 0.0, len);
        WalkSegment s;
        while (all.next(s)) {
            const std::int64_t m = s.coords[0] / kMacro +
                                   nm.x * (s.coords[1] / kMacro + nm.y * (s.coords[2] / kMacro));
            if (!skipped[std::size_t(m)])
                expected.push_back({s.cell, s.tIn, s.tOut});
        }

        std::vector<Brick> got;
        std::int64_t kept = 0;
        BrickWalk walk(ray, bricks, macro, nb, nm, kMacro, len, [&](std::int64_t cell) {
            const bool skip = skipped[std::size_t(cell)] != 0;
            kept += !skip;
            return skip;
        });
        while (walk.next(s)) got.push_back({s.cell, s.tIn, s.tOut});
        ++walks;
        keptCells += kept;

        ASSERT_EQ(got.size(), expected.size()) << "trial " << trial;
        for (std::size_t i = 0; i < got.size(); ++i) {
            EXPECT_EQ(got[i].cell, expected[i].cell) << "trial " << trial << ", brick " << i;
            EXPECT_EQ(got[i].tIn, expected[i].tIn) << "trial " << trial << ", brick " << i;
            EXPECT_EQ(got[i].tOut, expected[i].tOut) << "trial " << trial << ", brick " << i;
        }
    }
    EXPECT_EQ(walks, 400);
    EXPECT_GT(keptCells, walks);  // the walks crossed kept coarse cells, not only skipped ones
}

}  // namespace
}  // namespace lucent::render
