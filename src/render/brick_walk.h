// Private to the render module: the two-level walk of a ray through the skipping grid, as
// iterators that yield one cell crossing at a time (after pbrt-v4's DDAMajorantIterator): a
// 3D-DDA over one level (CellWalk), and the walk over the bricks of the coarse cells a caller
// does not skip (BrickWalk).
#pragma once

#include <lucent/core/math.h>

#include <algorithm>
#include <bit>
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
             double tTo) {
        start(ray, level, n, lo, hi, tFrom, tTo);
    }

    // (Re)starts the walk. Fields are set one by one and no array is indexed by a variable:
    // the compiler then keeps the walk's state in registers (docs/PERFORMANCE.md, "Kernel
    // notes"). The first cell is clamped to lo..hi; the walk goes on to walkLo..walkHi (the
    // same bounds unless given).
    [[gnu::always_inline]] void start(const WalkRay& ray,
                                      const WalkLevel& level,
                                      const std::int64_t n[3],
                                      const std::int64_t lo[3],
                                      const std::int64_t hi[3],
                                      double tFrom,
                                      double tTo) {
        start(ray, level, n, lo, hi, lo, hi, tFrom, tTo);
    }
    [[gnu::always_inline]] void start(const WalkRay& ray,
                                      const WalkLevel& level,
                                      const std::int64_t n[3],
                                      const std::int64_t lo[3],
                                      const std::int64_t hi[3],
                                      const std::int64_t walkLo[3],
                                      const std::int64_t walkHi[3],
                                      double tFrom,
                                      double tTo) {
        x_.set(ray, level, lo, hi, walkLo, walkHi, tFrom, 0);
        y_.set(ray, level, lo, hi, walkLo, walkHi, tFrom, 1);
        z_.set(ray, level, lo, hi, walkLo, walkHi, tFrom, 2);
        t0_ = x_.next();
        t1_ = y_.next();
        t2_ = z_.next();
        strideY_ = y_.step * n[0];
        strideZ_ = z_.step * n[0] * n[1];
        cell_ = x_.b + n[0] * (y_.b + n[1] * z_.b);
        tEnter_ = tFrom;
        tTo_ = tTo;
        done_ = false;
    }

    // After the walk ended at its tTo on a crossing (not at its bounds): takes that crossing
    // and goes on over [m.tIn, m.tOut] if the cell it enters lies in the coarse cell m (of
    // 2^shift cells per axis) that starts there: the cells a restart at m.tIn would give,
    // without its floors and products. False (nothing changed) otherwise.
    [[gnu::always_inline]] bool continueInto(const WalkSegment& m, int shift) {
        if (!(tPending_ == m.tIn))
            return false;
        std::int64_t bx = x_.b, by = y_.b, bz = z_.b;
        if (pendingAxis_ == 0) {
            bx += x_.step;
        } else if (pendingAxis_ == 1) {
            by += y_.step;
        } else {
            bz += z_.step;
        }
        if ((bx >> shift) != m.coords[0] || (by >> shift) != m.coords[1] ||
            (bz >> shift) != m.coords[2])
            return false;
        if (pendingAxis_ == 0) {
            x_.b = bx;
            cell_ += x_.step;
            t0_ = x_.next();
        } else if (pendingAxis_ == 1) {
            y_.b = by;
            cell_ += strideY_;
            t1_ = y_.next();
        } else {
            z_.b = bz;
            cell_ += strideZ_;
            t2_ = z_.next();
        }
        tEnter_ = m.tIn;
        tTo_ = m.tOut;
        done_ = false;
        return true;
    }

    // The next cell crossed; false once the walk has passed tTo.
    [[gnu::always_inline]] bool next(WalkSegment& s) {
        if (done_)
            return false;
        const int a = t0_ <= t1_ ? (t0_ <= t2_ ? 0 : 2) : (t1_ <= t2_ ? 1 : 2);
        const double tCross = a == 0 ? t0_ : a == 1 ? t1_ : t2_;
        const double tExit = std::min(tCross, tTo_);
        s.cell = cell_;
        s.coords[0] = x_.b;
        s.coords[1] = y_.b;
        s.coords[2] = z_.b;
        s.tIn = tEnter_;
        s.tOut = tExit;
        if (!(tCross < tTo_)) {
            done_ = true;
            pendingAxis_ = a;
            tPending_ = tCross;
            return true;
        }
        tEnter_ = tExit;
        if (a == 0) {
            x_.b += x_.step;
            cell_ += x_.step;
            t0_ = x_.next();
        } else if (a == 1) {
            y_.b += y_.step;
            cell_ += strideY_;
            t1_ = y_.next();
        } else {
            z_.b += z_.step;
            cell_ += strideZ_;
            t2_ = z_.next();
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
        [[gnu::always_inline]] void set(const WalkRay& ray,
                                        const WalkLevel& level,
                                        const std::int64_t lo[3],
                                        const std::int64_t hi[3],
                                        const std::int64_t walkLo[3],
                                        const std::int64_t walkHi[3],
                                        double tFrom,
                                        int a) {
            const double p = ray.o[a] + ray.d[a] * tFrom;
            b = std::clamp<std::int64_t>(
                static_cast<std::int64_t>(std::floor(p * level.invEdge[a])), lo[a], hi[a]);
            step = ray.d[a] > 0 ? 1 : -1;
            last = ray.d[a] > 0 ? walkHi[a] : ray.d[a] < 0 ? walkLo[a] : b;
            edge = level.edge[a];
            o = ray.o[a];
            invD = ray.invD[a];
            side = ray.d[a] > 0 ? 1 : 0;
        }
    };

    Axis x_, y_, z_;
    double t0_ = 0, t1_ = 0, t2_ = 0;  // the next crossing per axis
    std::int64_t strideY_ = 0, strideZ_ = 0, cell_ = 0;
    double tEnter_ = 0, tTo_ = 0;
    bool done_ = false;
    // The crossing the walk stopped at (tTo reached): its axis and parameter.
    int pendingAxis_ = 0;
    double tPending_ = std::numeric_limits<double>::infinity();
};

// The bricks along a ray over [0, tTo], coarse cell by coarse cell (cells of `macro` bricks
// per axis, a power of two): skipMacro(cell) is asked as each coarse cell is reached, so it
// may depend on what the caller has done with the bricks before it; the bricks of skipped
// cells are not visited. From one kept coarse cell into the next the brick walk goes on
// across the boundary instead of starting again at the position there.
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
          nx_(brickDims.x),
          ny_(brickDims.y),
          nz_(brickDims.z),
          macro_(macro),
          shift_(std::countr_zero(unsigned(macro))),
          skipMacro_(skipMacro) {
        const std::int64_t mn[3] = {macroDims.x, macroDims.y, macroDims.z};
        const std::int64_t zero[3] = {0, 0, 0}, mhi[3] = {mn[0] - 1, mn[1] - 1, mn[2] - 1};
        macroWalk_.start(ray, macroLevel, mn, zero, mhi, 0.0, tTo);
    }

    // The next brick crossed; false at the end of the ray.
    [[gnu::always_inline]] bool next(WalkSegment& s) {
        for (;;) {
            if (inMacro_ && brickWalk_.next(s))
                return true;
            WalkSegment m;
            bool adjacent = inMacro_;  // m follows the cell whose bricks were walked
            for (;;) {
                if (!macroWalk_.next(m))
                    return false;
                if (!skipMacro_(m.cell))
                    break;
                adjacent = false;
            }
            if (adjacent && brickWalk_.continueInto(m, shift_))
                continue;
            // The bricks of coarse cell m.
            const std::int64_t lo[3] = {m.coords[0] * macro_, m.coords[1] * macro_,
                                        m.coords[2] * macro_};
            const std::int64_t hi[3] = {std::min(nx_ - 1, lo[0] + macro_ - 1),
                                        std::min(ny_ - 1, lo[1] + macro_ - 1),
                                        std::min(nz_ - 1, lo[2] + macro_ - 1)};
            const std::int64_t n[3] = {nx_, ny_, nz_};
            const std::int64_t zero[3] = {0, 0, 0}, last[3] = {nx_ - 1, ny_ - 1, nz_ - 1};
            brickWalk_.start(ray_, brickLevel_, n, lo, hi, zero, last, m.tIn, m.tOut);
            inMacro_ = true;
        }
    }

private:
    const WalkRay& ray_;
    const WalkLevel& brickLevel_;
    std::int64_t nx_, ny_, nz_;
    std::int64_t macro_;
    int shift_;  // log2(macro_)
    SkipMacro skipMacro_;
    CellWalk macroWalk_, brickWalk_;
    bool inMacro_ = false;
};

}  // namespace lucent::render
