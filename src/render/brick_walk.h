// Private to the render module: the two-level walk of a ray through the skipping grid, as
// iterators that yield one cell crossing at a time (after pbrt-v4's DDAMajorantIterator): a
// 3D-DDA over one level (CellWalk), and the walk over the bricks of the coarse cells a caller
// does not skip (BrickWalk).
#pragma once

#include <lucent/core/math.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace lucent::render {

// The cells of one walk level: their edges in voxels per axis (powers of two, so the inverses
// are exact).
struct WalkLevel {
    double edge[3] = {8, 8, 8}, invEdge[3] = {0.125, 0.125, 0.125};
    void set(const double e[3]) {
        for (int a = 0; a < 3; ++a) {
            edge[a] = e[a];
            invEdge[a] = 1.0 / e[a];
        }
    }
};

// The ray the walks follow: index-space origin and direction per mm, in double, with 1 / d
// (0 where d is 0).
struct WalkRay {
    Vec3d o, d;
    double invD[3] = {};
};

// One cell crossed over ray parameters [tIn, tOut].
struct WalkSegment {
    std::int64_t cell = 0;        // linear index in the level's grid
    std::int64_t coords[3] = {};  // cell coordinates
    double tIn = 0, tOut = 0;
};

// A 3D-DDA over the cells lo..hi (inclusive) of a grid of n cells, for ray parameters
// [tFrom, tTo], in ray order. A crossing depends only on the boundary crossed, so a walk
// restricted to a coarse cell meets exactly the bricks a whole-grid walk would.
class CellWalk {
public:
    CellWalk() = default;
    CellWalk(const WalkRay& ray,
             const WalkLevel& level,
             const std::int64_t n[3],
             const std::int64_t lo[3],
             const std::int64_t hi[3],
             double tFrom,
             double tTo)
        : x_(axis(ray, level, lo, hi, tFrom, 0)),
          y_(axis(ray, level, lo, hi, tFrom, 1)),
          z_(axis(ray, level, lo, hi, tFrom, 2)),
          tNext_{x_.next(), y_.next(), z_.next()},
          strideY_(y_.step * n[0]),
          strideZ_(z_.step * n[0] * n[1]),
          cell_(x_.b + n[0] * (y_.b + n[1] * z_.b)),
          tEnter_(tFrom),
          tTo_(tTo) {}

    // The next cell crossed; false once the walk has passed tTo.
    [[gnu::always_inline]] bool next(WalkSegment& s) {
        if (done_)
            return false;
        const double t0 = tNext_[0], t1 = tNext_[1], t2 = tNext_[2];
        const int a = t0 <= t1 ? (t0 <= t2 ? 0 : 2) : (t1 <= t2 ? 1 : 2);
        const double tCross = a == 0 ? t0 : a == 1 ? t1 : t2;
        const double tExit = std::min(tCross, tTo_);
        s.cell = cell_;
        s.coords[0] = x_.b;
        s.coords[1] = y_.b;
        s.coords[2] = z_.b;
        s.tIn = tEnter_;
        s.tOut = tExit;
        if (!(tCross < tTo_)) {
            done_ = true;
            return true;
        }
        tEnter_ = tExit;
        // Each axis keeps its state in its own members (not arrays indexed by the axis): the
        // step chain stays in registers (docs/PERFORMANCE.md, "Kernel notes").
        if (a == 0) {
            x_.b += x_.step;
            cell_ += x_.step;
            tNext_[0] = x_.next();
        } else if (a == 1) {
            y_.b += y_.step;
            cell_ += strideY_;
            tNext_[1] = y_.next();
        } else {
            z_.b += z_.step;
            cell_ += strideZ_;
            tNext_[2] = z_.next();
        }
        return true;
    }

private:
    // Per axis: the cell coordinate, the coordinate at which the walk leaves the bounds (no
    // crossing beyond), the step and the side of the cell whose face comes next.
    struct Axis {
        std::int64_t b = 0, last = 0, step = 1;
        double edge = 1, o = 0, invD = 0;
        int side = 0;  // 1: the upper face comes next, 0: the lower one
        double next() const {
            if (b == last)
                return std::numeric_limits<double>::infinity();
            return (double(b + side) * edge - o) * invD;
        }
    };

    static Axis axis(const WalkRay& ray,
                     const WalkLevel& level,
                     const std::int64_t lo[3],
                     const std::int64_t hi[3],
                     double tFrom,
                     int a) {
        const double p = ray.o[a] + ray.d[a] * tFrom;
        Axis x;
        x.b = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(p * level.invEdge[a])),
                                       lo[a], hi[a]);
        x.step = ray.d[a] > 0 ? 1 : -1;
        x.last = ray.d[a] > 0 ? hi[a] : ray.d[a] < 0 ? lo[a] : x.b;
        x.edge = level.edge[a];
        x.o = ray.o[a];
        x.invD = ray.invD[a];
        x.side = ray.d[a] > 0 ? 1 : 0;
        return x;
    }

    Axis x_, y_, z_;
    double tNext_[3] = {};
    std::int64_t strideY_ = 0, strideZ_ = 0, cell_ = 0;
    double tEnter_ = 0, tTo_ = 0;
    bool done_ = false;
};

// The bricks along a ray over [0, tTo], coarse cell by coarse cell (cells of `macro` bricks
// per axis): skipMacro(cell) is asked as each coarse cell is reached, so it may depend on what
// the caller has done with the bricks before it; the bricks of skipped cells are not visited.
template <class SkipMacro>
class BrickWalk {
public:
    BrickWalk(const WalkRay& ray,
              const WalkLevel& brickLevel,
              const WalkLevel& macroLevel,
              const Vec3i& brickDims,
              const Vec3i& macroDims,
              int macro,
              double tTo,
              SkipMacro skipMacro)
        : ray_(ray),
          brickLevel_(brickLevel),
          n_{brickDims.x, brickDims.y, brickDims.z},
          macro_(macro),
          skipMacro_(skipMacro) {
        const std::int64_t mn[3] = {macroDims.x, macroDims.y, macroDims.z};
        const std::int64_t zero[3] = {0, 0, 0}, mhi[3] = {mn[0] - 1, mn[1] - 1, mn[2] - 1};
        macroWalk_ = CellWalk(ray, macroLevel, mn, zero, mhi, 0.0, tTo);
    }

    // The next brick crossed; false at the end of the ray.
    [[gnu::always_inline]] bool next(WalkSegment& s) {
        for (;;) {
            if (inMacro_ && brickWalk_.next(s))
                return true;
            WalkSegment m;
            do {
                if (!macroWalk_.next(m))
                    return false;
            } while (skipMacro_(m.cell));
            std::int64_t lo[3], hi[3];
            for (int a = 0; a < 3; ++a) {
                lo[a] = m.coords[a] * macro_;
                hi[a] = std::min(n_[a] - 1, lo[a] + macro_ - 1);
            }
            brickWalk_ = CellWalk(ray_, brickLevel_, n_, lo, hi, m.tIn, m.tOut);
            inMacro_ = true;
        }
    }

private:
    const WalkRay& ray_;
    const WalkLevel& brickLevel_;
    std::int64_t n_[3];
    std::int64_t macro_;
    SkipMacro skipMacro_;
    CellWalk macroWalk_, brickWalk_;
    bool inMacro_ = false;
};

}  // namespace lucent::render
