// Private to the render module: the per-ray kernels, written once as templates over the
// arithmetic type (float for renders, double for the reference), the voxel type and the
// classifier (baked lookup table or exact transfer functions).
#pragma once

#include <lucent/render/scene.h>
#include <lucent/transfer/lookup_table.h>
#include <lucent/volume/min_max_grid.h>
#include <lucent/volume/sampling.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

#include "render/simd_filter.h"
#include "render/simd_shade.h"

namespace lucent::render {

// What frames derive from the appearance, the sample distance and the volume (its brick
// grid): the lookup table, the shading and SIMD filter tables, the skipping masks. Renderer
// keeps them while these inputs stay the same, so a moving camera does not rebuild them.
struct AppearanceTables {
    // The inputs they were built from (besides the volume, which Renderer keeps them for).
    struct Inputs {
        const MinMaxGrid* grid = nullptr;  // null: no skipping
        transfer::Appearance appearance;
        RenderMode mode = RenderMode::Composite;
        std::vector<transfer::IsoSurfaceStyle> isos;
        double stepMm = 0;
        bool reference = false, simd = true;
        bool operator==(const Inputs&) const = default;
    } inputs;

    transfer::BakedLookupTable lut;  // float renders (the reference classifies exactly)

    // ndl^specularPower at ndl = i / kSpecularTableSize (float renders; the reference uses pow).
    static constexpr int kSpecularTableSize = 1024;
    std::vector<float> specularTable;

    // The SIMD visibility filter of the composite kernel (16-bit voxels, float renders).
    VisibilityFlags visibility;

    double valueSpan = 1;  // the volume's value range (brick bounds, or the voxels without a grid)

    std::vector<std::uint8_t> brickEmpty;  // per brick of inputs.grid: no visible sample
    // A coarser level over the bricks, so that rays cross air in few steps: cells of
    // kMacro^3 bricks, empty when all their bricks are, with the bounds of their bricks.
    static constexpr int kMacro = 4;
    Vec3i macroDims{1, 1, 1};
    std::vector<std::uint8_t> macroEmpty;
    std::vector<float> macroMin, macroMax;
};

// Everything a ray needs, prepared once per frame.
struct Prepared {
    const transfer::Appearance* appearance = nullptr;
    RenderMode mode = RenderMode::Composite;
    Vec3i dims;
    Affine3 indexFromWorld;
    Mat3 gradientWorldFromIndex;  // A^{-T}, A = linear part of worldFromIndex
    double stepMm = 0.5;
    bool parallel = false;
    Interpolation interpolation = Interpolation::Trilinear;
    double termination = 0.99;
    bool reference = false;
    int bisectIterations = 8;
    Vec3d boxLower, boxUpper;       // index space, crop applied
    std::vector<ClipPlane> planes;  // unit normals
    std::optional<OrthogonalPlanes> slicePlanes;

    bool shading = true;
    double ambient = 0.15, diffuse = 0.75, specular = 0.25, specularPower = 20;
    double fullShadingGradient = 1;  // |grad| (value/mm) at which shading is at full strength
    bool gradientOpacity = false;
    double opacityExponent = 1;  // step / referenceStep
    transfer::ValueInterval window{0, 1};
    std::vector<transfer::IsoSurfaceStyle> isos;  // sorted by value
    std::vector<std::array<double, 3>> isoLinear;

    const AppearanceTables* tables = nullptr;
    bool simd = true;  // the SIMD kernels (16-bit voxels, float renders)

    // The voxels in bricks for the SIMD kernels (null: they read the volume's own layout).
    const BrickedVoxels* bricks = nullptr;

    const MinMaxGrid* grid = nullptr;  // null: no skipping
    // MIP / MinIP: how far below (above) the neighbouring pixel's extreme a ray first looks.
    double guessMargin = 0;
};

// One buffer pixel: premultiplied linear RGB + alpha (composite, isosurface) or the projected
// value (MIP, MinIP, average).
struct PixelOut {
    double r = 0, g = 0, b = 0, a = 0;
    double value = 0;
    bool hit = false;
};

// The baked table repacked for the per-sample path: the opacities alone (16 KiB, stays in L1)
// decide first and the colour is read only for visible samples; both tables carry a copy of
// the last entry so that entry i + 1 always exists. Values equal BakedLookupTable::lookup.
class LutClassifier {
public:
    explicit LutClassifier(const transfer::BakedLookupTable& lut)
        : lower_(float(lut.lowerValue())),
          invBin_(lut.inverseBinWidth()),
          last_(float(lut.size() - 1)) {
        rgb_.reserve(lut.entries().size() + 1);
        alpha_.reserve(lut.entries().size() + 1);
        for (const auto& e : lut.entries()) {
            rgb_.push_back({e[0], e[1], e[2], 0.0f});
            alpha_.push_back(e[3]);
        }
        rgb_.push_back(rgb_.back());
        alpha_.push_back(alpha_.back());
    }

    // false for an invisible value (rgba untouched), else rgba = lookup(v).
    [[gnu::always_inline]] bool visible(float v, std::array<float, 4>& rgba) const {
        float t = (v - lower_) * invBin_;
        if (!(t > 0.0f))
            t = 0.0f;  // NaN reads entry 0
        if (t >= last_)
            t = last_;
        const int i = static_cast<int>(t);
        const float f = t - float(i);
        const float* al = alpha_.data() + i;
        const float alpha = al[0] + f * (al[1] - al[0]);
        if (!(alpha > 0.0f))
            return false;
        const auto& a = rgb_[std::size_t(i)];
        const auto& b = rgb_[std::size_t(i) + 1];
        rgba = {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]),
                alpha};
        return true;
    }

    // The tables for the SIMD shader (each with the guard entry).
    const float* alphaTable() const { return alpha_.data(); }
    const float* rgbTable() const { return rgb_.front().data(); }
    float lower() const { return lower_; }
    float inverseBinWidth() const { return invBin_; }
    float lastEntry() const { return last_; }

private:
    float lower_, invBin_, last_;
    std::vector<std::array<float, 4>> rgb_;
    std::vector<float> alpha_;
};

// The reference classifier: the transfer functions evaluated exactly in double.
struct ExactClassifier {
    const transfer::Appearance* appearance;
    double exponent;  // opacity correction exponent (1 = return the uncorrected opacity)
    std::array<double, 4> operator()(double v) const {
        const auto c = appearance->color.evaluate(v);
        const double alpha = appearance->scalarOpacity.evaluate(v);
        return {transfer::srgbToLinear(c[0]), transfer::srgbToLinear(c[1]),
                transfer::srgbToLinear(c[2]),
                exponent == 1.0 ? alpha : transfer::correctOpacity(alpha, exponent, 1.0)};
    }
    bool visible(double v, std::array<double, 4>& rgba) const {
        rgba = (*this)(v);
        return rgba[3] > 0.0;
    }
};

template <class Real, class T, class Cls>
class RayCaster {
public:
    using V3 = Vec3<Real>;
    static constexpr bool kFast = std::is_same_v<Real, float>;
    static constexpr bool kFilter = kFast && kHaveSimdFilter && kSimdFilterVoxel<T>;

    RayCaster(const Prepared& prep, const T* data, const Cls& cls)
        : p_(prep), s_(data, prep.dims), cls_(cls) {
        if constexpr (kFilter) {
            if (prep.simd && prep.interpolation == Interpolation::Trilinear &&
                !prep.tables->visibility.flags.empty() && SimdFilter<T>::usable(prep.dims)) {
                filter_.emplace(data, prep.dims, prep.tables->visibility, prep.bricks);
                if constexpr (std::is_same_v<Cls, LutClassifier>) {
                    if (!prep.gradientOpacity && prep.dims.x >= 4 && prep.dims.y >= 4 &&
                        prep.dims.z >= 4) {
                        shading_ = simdShading(prep, cls);
                        shader_.emplace(*filter_, prep.dims, shading_);
                    }
                }
            }
        }
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) g_[r][c] = Real(prep.gradientWorldFromIndex.m[r][c]);
        }
        invDt_ = 1.0 / double(Real(prep.stepMm));
        if (prep.grid) {
            const Vec3i size = prep.grid->brickSize();
            constexpr int k = AppearanceTables::kMacro;
            const double brick[3] = {double(size.x), double(size.y), double(size.z)};
            const double macro[3] = {brick[0] * k, brick[1] * k, brick[2] * k};
            brickLevel_.set(brick);
            macroLevel_.set(macro);
            nb_ = prep.grid->brickDims();
        }
    }

    // extremeHint (MIP / MinIP, may be null): in, the neighbouring pixel's value as a guess;
    // out, this pixel's value.
    PixelOut trace(const Ray& ray,
                   double offset,
                   std::int64_t& samples,
                   float* extremeHint = nullptr) const {
        PixelOut out;
        double t0 = p_.parallel ? -std::numeric_limits<double>::infinity() : 0.0;
        double t1 = std::numeric_limits<double>::infinity();
        const Vec3d oI = p_.indexFromWorld.apply(ray.origin);
        const Vec3d dI = p_.indexFromWorld.applyToVector(ray.direction);
        // Slabs of the (cropped) box in index space; t stays in world mm along the ray. The
        // inverse direction serves the brick walks too.
        double invD[3] = {0, 0, 0};
        for (int a = 0; a < 3; ++a) {
            if (std::abs(dI[a]) < 1e-12) {
                if (oI[a] < p_.boxLower[a] || oI[a] > p_.boxUpper[a])
                    return out;
                if (dI[a] != 0.0)
                    invD[a] = 1.0 / dI[a];
                continue;
            }
            invD[a] = 1.0 / dI[a];
            double ta = (p_.boxLower[a] - oI[a]) * invD[a], tb = (p_.boxUpper[a] - oI[a]) * invD[a];
            if (ta > tb)
                std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
        }
        for (const ClipPlane& plane : p_.planes) {
            const double side = dot(ray.origin - plane.pointMm, plane.normal);
            const double dn = dot(ray.direction, plane.normal);
            if (std::abs(dn) < 1e-12) {
                if (side < 0)
                    return out;
                continue;
            }
            const double t = -side / dn;
            if (dn > 0) {
                t0 = std::max(t0, t);
            } else {
                t1 = std::min(t1, t);
            }
        }
        // Orthogonal planes: the nearest one ends the volume part of the ray, and its grey is
        // composited behind whatever the volume contributed in front of it.
        PlaneHit plane;
        if (p_.slicePlanes) {
            plane = nearestPlane(ray, t0);
            if (!p_.slicePlanes->volume)
                t1 = t0;
            t1 = std::min(t1, plane.t);
        }
        if (t1 > t0)
            castVolume(ray, oI, dI, invD, t0, t1, offset, out, samples, extremeHint);
        if (plane.hit) {
            const double a = 1 - out.a;
            out.r += a * plane.linearGrey;
            out.g += a * plane.linearGrey;
            out.b += a * plane.linearGrey;
            out.a = 1;
            out.hit = true;
        }
        return out;
    }

private:
    struct PlaneHit {
        bool hit = false;
        double t = std::numeric_limits<double>::infinity();
        double linearGrey = 0;
    };

    PlaneHit nearestPlane(const Ray& ray, double tMin) const {
        PlaneHit best;
        const OrthogonalPlanes& op = *p_.slicePlanes;
        const double lo = -0.5 - 1e-9;
        for (int a = 0; a < 3; ++a) {
            if (std::abs(ray.direction[a]) < 1e-12)
                continue;
            const double t = (op.pointMm[a] - ray.origin[a]) / ray.direction[a];
            if (!(t >= tMin) || !(t < best.t))
                continue;
            const Vec3d pI = p_.indexFromWorld.apply(ray.origin + ray.direction * t);
            bool inside = true;
            for (int b = 0; b < 3; ++b)
                inside = inside && pI[b] >= lo && pI[b] <= double(p_.dims[b]) - 0.5 + 1e-9;
            if (!inside)
                continue;
            best.hit = true;
            best.t = t;
            const auto clampTo = [&](double x, int b) {
                return std::clamp(x, 0.0, double(p_.dims[b] - 1));
            };
            const double v = double(s_.sample(Real(clampTo(pI.x, 0)), Real(clampTo(pI.y, 1)),
                                              Real(clampTo(pI.z, 2)), Interpolation::Trilinear));
            const double w = op.window.upper - op.window.lower;
            const double grey = std::clamp(
                w > 0 ? (v - op.window.lower) / w : (v >= op.window.upper ? 1.0 : 0.0), 0.0, 1.0);
            best.linearGrey = transfer::srgbToLinear(grey);
        }
        return best;
    }

    void castVolume(const Ray& ray,
                    const Vec3d& oI,
                    const Vec3d& dI,
                    const double invD[3],
                    double t0,
                    double t1,
                    double offset,
                    PixelOut& out,
                    std::int64_t& samples,
                    float* extremeHint) const {
        out.hit = true;
        Ctx c;
        const Vec3d entry = oI + dI * t0;
        c.o = V3(Real(entry.x), Real(entry.y), Real(entry.z));
        c.oD = entry;
        c.dD = dI;
        c.d = V3(Real(dI.x), Real(dI.y), Real(dI.z));
        c.len = Real(t1 - t0);
        c.dt = Real(p_.stepMm);
        c.offset = Real(offset);
        c.light = V3(Real(-ray.direction.x), Real(-ray.direction.y), Real(-ray.direction.z));
        for (int a = 0; a < 3; ++a) c.invD[a] = invD[a];
        c.invDt = invDt_;
        c.eps = 1e-3 + 0.01 * double(c.dt);
        switch (p_.mode) {
            case RenderMode::Composite:
                composite(c, out, samples);
                break;
            case RenderMode::Mip:
            case RenderMode::MinIp:
            case RenderMode::Average:
                projection(c, out, samples, extremeHint);
                break;
            case RenderMode::Isosurface:
                isosurface(c, out, samples);
                break;
        }
    }

    struct Ctx {
        V3 o, d;  // entry point and direction per mm, index space
        Real len = 0, dt = 0, offset = 0;
        Vec3d oD, dD;         // the same in double (brick traversal)
        double invD[3] = {};  // 1 / dD (0 where dD is 0)
        double invDt = 1;     // 1 / dt
        double eps = 0;       // the margin of samplesOf
        V3 light;             // unit, towards the light (headlight), world space
    };

    V3 at(const Ctx& c, Real s) const { return c.o + c.d * s; }
    Real value(const V3& p) const { return s_.sample(p.x, p.y, p.z, p_.interpolation); }
    Real sLattice(const Ctx& c, std::int64_t i) const { return (Real(i) + c.offset) * c.dt; }

    V3 gradientWorld(const V3& p) const {
        // Float renders share the interpolation weights between the three differences; the
        // double reference keeps the six independent trilinear evaluations.
        const V3 gi =
            kFast ? s_.gradientIndexShared(p.x, p.y, p.z) : s_.gradientIndex(p.x, p.y, p.z);
        return {g_[0][0] * gi.x + g_[0][1] * gi.y + g_[0][2] * gi.z,
                g_[1][0] * gi.x + g_[1][1] * gi.y + g_[1][2] * gi.z,
                g_[2][0] * gi.x + g_[2][1] * gi.y + g_[2][2] * gi.z};
    }

    std::int64_t brickOf(const V3& p, std::int64_t& bx, std::int64_t& by, std::int64_t& bz) const {
        const double* inv = brickLevel_.invEdge;
        bx = std::clamp<std::int64_t>(static_cast<std::int64_t>(p.x * Real(inv[0])), 0, nb_.x - 1);
        by = std::clamp<std::int64_t>(static_cast<std::int64_t>(p.y * Real(inv[1])), 0, nb_.y - 1);
        bz = std::clamp<std::int64_t>(static_cast<std::int64_t>(p.z * Real(inv[2])), 0, nb_.z - 1);
        return bx + nb_.x * (by + nb_.y * bz);
    }

    // The lattice index of the first sample past the brick containing sample i.
    std::int64_t nextAfterBrick(
        const Ctx& c, std::int64_t i, std::int64_t bx, std::int64_t by, std::int64_t bz) const {
        const Real s = sLattice(c, i);
        const V3 p = at(c, s);
        Real exit = std::numeric_limits<Real>::infinity();
        const std::int64_t b[3] = {bx, by, bz};
        const std::int64_t n[3] = {nb_.x, nb_.y, nb_.z};
        for (int a = 0; a < 3; ++a) {
            const Real d = c.d[a];
            const Real edge = Real(brickLevel_.edge[a]);
            if (d > Real(0) && b[a] + 1 < n[a])
                exit = std::min(exit, (Real(b[a] + 1) * edge - p[a]) / d);
            if (d < Real(0) && b[a] > 0)
                exit = std::min(exit, (Real(b[a]) * edge - p[a]) / d);
        }
        if (!(exit < c.len))
            return std::numeric_limits<std::int64_t>::max();
        const auto next = static_cast<std::int64_t>(std::ceil((s + exit) / c.dt - c.offset));
        return std::max(i + 1, next);
    }

    // Blinn-Phong with a headlight (h = l), two-sided, faded in with the gradient magnitude
    // (weightScale = 1 / the magnitude of full shading).
    V3 shadeWith(const V3& rgb, const V3& gw, const V3& light, Real weightScale) const {
        const Real gm = length(gw);
        const Real w = std::min(Real(1), gm * weightScale);
        const Real ndl = gm > Real(0) ? std::abs(dot(gw, light)) / gm : Real(0);
        const Real diffuse = Real(p_.ambient) + Real(p_.diffuse) * (w * ndl + (Real(1) - w));
        Real spec = 0;
        if (ndl > Real(0)) {
            if constexpr (kFast) {
                spec = Real(p_.specular) * w * specularPow(ndl);
            } else {
                spec = Real(p_.specular) * w * std::pow(ndl, Real(p_.specularPower));
            }
        }
        return {rgb.x * diffuse + spec, rgb.y * diffuse + spec, rgb.z * diffuse + spec};
    }

    // ndl^specularPower from the table, linear in between (error < 1e-4 for powers up to 128).
    Real specularPow(Real ndl) const {
        const Real t = std::min(ndl, Real(1)) * Real(AppearanceTables::kSpecularTableSize);
        const auto i = std::min(static_cast<int>(t), AppearanceTables::kSpecularTableSize - 1);
        const Real f = t - Real(i);
        const float* e = p_.tables->specularTable.data() + i;
        return Real(e[0]) + f * (Real(e[1]) - Real(e[0]));
    }

    // Samples i = 0 .. count-1 lie at s_i = (i + offset) * dt < len (the float lattice).
    std::int64_t sampleCount(const Ctx& c) const {
        auto n = static_cast<std::int64_t>(std::ceil(double(c.len) * c.invDt - double(c.offset)));
        n = std::max<std::int64_t>(n, 0);
        while (n > 0 && !(sLattice(c, n - 1) < c.len)) --n;
        while (sLattice(c, n) < c.len) ++n;
        return n;
    }

    // The cells of one walk level: their edges in voxels per axis (powers of two, so the
    // inverses are exact).
    struct Level {
        double edge[3] = {8, 8, 8}, invEdge[3] = {0.125, 0.125, 0.125};
        void set(const double e[3]) {
            for (int a = 0; a < 3; ++a) {
                edge[a] = e[a];
                invEdge[a] = 1.0 / e[a];
            }
        }
    };

    // A 3D-DDA (double precision) over the cells of one grid level in a grid of n cells, for
    // ray parameters [tFrom, tTo] and staying inside the cells lo..hi (inclusive):
    // visit(cell, coords, tIn, tOut) in ray order; false stops the walk (walkCells then
    // returns false). The boundary parameters depend only on the boundary, so a walk
    // restricted to a coarse cell meets exactly the bricks a whole-grid walk would. Each axis
    // keeps its cell, next crossing and bounds in scalars of its own rather than in arrays
    // indexed by the axis (store-load round trips on the chain from one step to the next):
    // 1-5% of a CT frame, and another 1-2% for the cell coordinates and bounds.
    template <class Visit>
    bool walkCells(const Ctx& c,
                   const Level& level,
                   const std::int64_t n[3],
                   const std::int64_t lo[3],
                   const std::int64_t hi[3],
                   double tFrom,
                   double tTo,
                   Visit&& visit) const {
        // Per axis: the cell coordinate, the coordinate at which the walk leaves the bounds
        // (no crossing beyond), the step and the side of the cell whose face comes next.
        struct Axis {
            std::int64_t b, last, step;
            double edge, o, invD;
            int side;  // 1: the upper face comes next, 0: the lower one
            double next() const {
                if (b == last)
                    return std::numeric_limits<double>::infinity();
                return (double(b + side) * edge - o) * invD;
            }
        };
        auto axis = [&](int a) {
            const double p = c.oD[a] + c.dD[a] * tFrom;
            Axis x;
            x.b = std::clamp<std::int64_t>(
                static_cast<std::int64_t>(std::floor(p * level.invEdge[a])), lo[a], hi[a]);
            x.step = c.dD[a] > 0 ? 1 : -1;
            x.last = c.dD[a] > 0 ? hi[a] : c.dD[a] < 0 ? lo[a] : x.b;
            x.edge = level.edge[a];
            x.o = c.oD[a];
            x.invD = c.invD[a];
            x.side = c.dD[a] > 0 ? 1 : 0;
            return x;
        };
        Axis ax = axis(0), ay = axis(1), az = axis(2);
        double t0 = ax.next(), t1 = ay.next(), t2 = az.next();
        const std::int64_t sy = ay.step * n[0], sz = az.step * n[0] * n[1];
        std::int64_t cell = ax.b + n[0] * (ay.b + n[1] * az.b);
        double tEnter = tFrom;
        for (;;) {
            const int a = t0 <= t1 ? (t0 <= t2 ? 0 : 2) : (t1 <= t2 ? 1 : 2);
            const double tCross = a == 0 ? t0 : a == 1 ? t1 : t2;
            const double tExit = std::min(tCross, tTo);
            const std::int64_t coords[3] = {ax.b, ay.b, az.b};
            if (!visit(cell, coords, tEnter, tExit))
                return false;
            if (!(tCross < tTo))
                return true;
            tEnter = tExit;
            if (a == 0) {
                ax.b += ax.step;
                cell += ax.step;
                t0 = ax.next();
            } else if (a == 1) {
                ay.b += ay.step;
                cell += sy;
                t1 = ay.next();
            } else {
                az.b += az.step;
                cell += sz;
                t2 = az.next();
            }
        }
    }

    // The lattice samples of a brick crossed over [tIn, tOut], widened by a small margin at
    // both ends so that samples whose float position falls into it (versus the double
    // traversal) are never lost: [i0, i1) within [0, count).
    std::pair<std::int64_t, std::int64_t> samplesOf(const Ctx& c,
                                                    double tIn,
                                                    double tOut,
                                                    std::int64_t count) const {
        const double invDt = c.invDt, off = double(c.offset), len = double(c.len), eps = c.eps;
        const std::int64_t i0 = std::clamp<std::int64_t>(
            static_cast<std::int64_t>(std::ceil((tIn - eps) * invDt - off)), 0, count);
        std::int64_t i1 = count;
        if (tOut + eps < len) {
            i1 = std::clamp<std::int64_t>(
                static_cast<std::int64_t>(std::ceil((tOut + eps) * invDt - off)), i0, count);
        }
        return {i0, i1};
    }

    // The bricks of coarse cell `m` (coordinates mc): walk bounds for walkCells.
    void bricksOfMacro(const std::int64_t mc[3], std::int64_t lo[3], std::int64_t hi[3]) const {
        const std::int64_t n[3] = {nb_.x, nb_.y, nb_.z};
        for (int a = 0; a < 3; ++a) {
            lo[a] = mc[a] * AppearanceTables::kMacro;
            hi[a] = std::min(n[a] - 1, lo[a] + AppearanceTables::kMacro - 1);
        }
    }

    // Walks the coarse level, then the bricks of its non-skipped cells: the bricks for which
    // skip(brick) holds are stepped over, the samples of the others run as range(i0, i1)
    // (return false to stop) in ray order, each sample at most once.
    template <class SkipMacro, class Skip, class Range>
    void traverseBricks(
        const Ctx& c, std::int64_t count, SkipMacro&& skipMacro, Skip&& skip, Range&& range) const {
        const std::int64_t n[3] = {nb_.x, nb_.y, nb_.z};
        const std::int64_t mn[3] = {p_.tables->macroDims.x, p_.tables->macroDims.y,
                                    p_.tables->macroDims.z};
        const std::int64_t zero[3] = {0, 0, 0}, mhi[3] = {mn[0] - 1, mn[1] - 1, mn[2] - 1};
        // Consecutive kept bricks run as one range [pendingLo, iNext): fewer part-filled
        // 8-sample chunks, the same samples.
        constexpr std::int64_t kMaxPending = 64;
        std::int64_t iNext = 0, pendingLo = 0;
        bool go = true;
        auto flush = [&] {
            if (iNext > pendingLo)
                go = range(pendingLo, iNext);
            pendingLo = iNext;
            return go;
        };
        auto brick = [&](std::int64_t b, const std::int64_t*, double tIn, double tOut) {
            if (skip(b))
                return true;
            auto [i0, i1] = samplesOf(c, tIn, tOut, count);
            i0 = std::max(i0, iNext);
            if (i1 > i0) {
                if (i0 != iNext && !flush())
                    return false;
                pendingLo = i0 == iNext ? pendingLo : i0;
                iNext = i1;
                // Run long stretches early: the ray may end (opaque) well before the run does.
                if (iNext - pendingLo >= kMaxPending && !flush())
                    return false;
            }
            return iNext < count;
        };
        walkCells(c, macroLevel_, mn, zero, mhi, 0.0, double(c.len),
                  [&](std::int64_t m, const std::int64_t* mc, double tIn, double tOut) {
                      if (skipMacro(m))
                          return true;
                      std::int64_t lo[3], hi[3];
                      bricksOfMacro(mc, lo, hi);
                      return walkCells(c, brickLevel_, n, lo, hi, tIn, tOut, brick);
                  });
        if (go)
            flush();
    }

    void composite(const Ctx& c, PixelOut& out, std::int64_t& samples) const {
        Real r = 0, g = 0, b = 0, transmittance = 1;
        const Real opaque =
            Real(1) - Real(p_.termination);  // early ray termination at this transmittance
        const Real weightScale = Real(1) / Real(p_.fullShadingGradient);
        const bool needGradient = p_.shading || p_.gradientOpacity;
        std::int64_t n = 0;
        // Front to back: a sample weighs its opacity times the light still passing. Kept as
        // transmittance, each sample adds one FMA to the ray's chain of dependent operations
        // (accumulating opacity took a subtraction, a product and a sum; 2-4% of a CT frame).
        // False once the ray is opaque.
        auto blend = [&](Real a, Real cr, Real cg, Real cb) {
            const Real w = transmittance * a;
            r += w * cr;
            g += w * cg;
            b += w * cb;
            transmittance = std::fma(-transmittance, a, transmittance);
            return transmittance > opaque;
        };
        // One sample; false once the ray is opaque.
        auto evaluate = [&](std::int64_t i) {
            const V3 p = at(c, sLattice(c, i));
            const Real v = value(p);
            std::array<Real, 4> rgba;
            if (!cls_.visible(v, rgba))
                return true;
            Real a = Real(rgba[3]);
            V3 col{Real(rgba[0]), Real(rgba[1]), Real(rgba[2])};
            if (needGradient) {
                const V3 gw = gradientWorld(p);
                if (p_.gradientOpacity) {
                    const Real f =
                        Real(p_.appearance->gradientOpacity.evaluate(double(length(gw))));
                    a = Real(transfer::correctOpacity(double(a * f), p_.opacityExponent, 1.0));
                    if (!(a > Real(0)))
                        return true;
                }
                if (p_.shading)
                    col = shadeWith(col, gw, c.light, weightScale);
            }
            return blend(a, col.x, col.y, col.z);
        };
        auto sample = [&](std::int64_t i) {
            ++n;
            return evaluate(i);
        };
        auto range = [&](std::int64_t i0, std::int64_t i1) {
            if constexpr (kFilter) {
                if (filter_) {
                    // 8 samples at a time through the filter; the scalar kernel evaluates only
                    // the ones it keeps (the others have zero opacity there too).
                    const float o[3] = {c.o.x, c.o.y, c.o.z}, d[3] = {c.d.x, c.d.y, c.d.z};
                    const float light[3] = {c.light.x, c.light.y, c.light.z};
                    // Each chunk's lanes are computed a chunk ahead: their gathers then overlap
                    // the shading of the chunk before, and the shader can ask for the voxels
                    // the next chunk's gradient needs (together 3-4% of a CT frame).
                    SimdLanes next = filter_->lanes(i0, o, d, c.offset, c.dt);
                    for (std::int64_t i = i0; i < i1; i += 8) {
                        const SimdLanes lanes = next;
                        const bool more = i + 8 < i1;
                        if (more)
                            next = filter_->lanes(i + 8, o, d, c.offset, c.dt);
                        int m = filter_->mask(lanes);
                        const std::int64_t left = i1 - i;
                        if (left < 8)
                            m &= (1 << left) - 1;
                        n += std::min<std::int64_t>(left, 8);
                        if (!m)
                            continue;
                        if (shader_ && more)
                            shader_->prefetch(next);
                        SimdRgba rgba;
                        if (shader_ && shader_->shade(lanes, m, light, weightScale, rgba)) {
                            while (m) {
                                const int k = __builtin_ctz(unsigned(m));
                                m &= m - 1;
                                if (!blend(rgba[3][k], rgba[0][k], rgba[1][k], rgba[2][k]))
                                    return false;
                            }
                            continue;
                        }
                        while (m) {
                            const int k = __builtin_ctz(unsigned(m));
                            m &= m - 1;
                            if (!evaluate(i + k))
                                return false;
                        }
                    }
                    return true;
                }
            }
            for (std::int64_t i = i0; i < i1; ++i) {
                if (!sample(i))
                    return false;
            }
            return true;
        };
        const std::int64_t count = sampleCount(c);
        if (!p_.grid) {
            range(0, count);
        } else {
            const std::uint8_t* empty = p_.tables->brickEmpty.data();
            const std::uint8_t* macroEmpty = p_.tables->macroEmpty.data();
            traverseBricks(
                c, count, [&](std::int64_t m) { return macroEmpty[m] != 0; },
                [&](std::int64_t brick) { return empty[brick] != 0; }, range);
        }
        samples += n;
        out.r = r;
        out.g = g;
        out.b = b;
        out.a = Real(1) - transmittance;
    }

    // MIP / MinIP with the most promising brick first: one walk records the bricks along the
    // ray with their bounds (maximum for MIP, minimum for MinIP); the most extreme brick is
    // sampled first, then the others in ray order unless their bound cannot beat the running
    // extreme, each brick's widened sample range whole (neighbours may share border samples:
    // harmless for an extreme). The result is the extreme of sampling everything. (Walking
    // the coarse level first measured slower here: its bounds are too loose to prune with.)
    // Returns false (nothing done) when the ray crosses too many bricks for the buffer.
    template <class Range>
    bool extremeFirst(const Ctx& c,
                      std::int64_t count,
                      bool isMax,
                      Real& best,
                      std::int64_t& n,
                      Range&& range) const {
        constexpr int kMaxBricks = 512;
        float key[kMaxBricks];
        double tIn[kMaxBricks], tOut[kMaxBricks];
        int nb = 0;
        const float* bounds = isMax ? p_.grid->maxData() : p_.grid->minData();
        const std::int64_t dims[3] = {nb_.x, nb_.y, nb_.z};
        const std::int64_t zero[3] = {0, 0, 0}, hi[3] = {dims[0] - 1, dims[1] - 1, dims[2] - 1};
        const bool all =
            walkCells(c, brickLevel_, dims, zero, hi, 0.0, double(c.len),
                      [&](std::int64_t brick, const std::int64_t*, double t0, double t1) {
                          if (nb == kMaxBricks)
                              return false;
                          key[nb] = bounds[brick];
                          tIn[nb] = t0;
                          tOut[nb] = t1;
                          ++nb;
                          return true;
                      });
        if (!all)
            return false;
        auto sampleBrick = [&](int k) {
            const auto [i0, i1] = samplesOf(c, tIn[k], tOut[k], count);
            if (i1 > i0)
                range(i0, i1);
        };
        int first = 0;
        for (int k = 1; k < nb; ++k) {
            if (isMax ? key[k] > key[first] : key[k] < key[first])
                first = k;
        }
        sampleBrick(first);
        for (int k = 0; k < nb; ++k) {
            if (k == first)
                continue;
            if (n > 0 && (isMax ? !(Real(key[k]) > best) : !(Real(key[k]) < best)))
                continue;
            sampleBrick(k);
        }
        return true;
    }

    // MIP / MinIP from a guess g of the extreme (the neighbouring pixel's, less a margin):
    // only coarse cells and bricks whose bound beats max(g, running extreme) are walked and
    // sampled. When the extreme found beats g it is exact (every brick left out is bounded by
    // g or by the extreme found); otherwise returns false and the samples taken so far stay
    // valid for the full search.
    template <class Range>
    bool aboveGuess(const Ctx& c,
                    std::int64_t count,
                    bool isMax,
                    Real guess,
                    Real& best,
                    std::int64_t& n,
                    Range&& range) const {
        auto beats = [&](float key) {
            const Real bar =
                n == 0 ? guess : (isMax ? std::max(guess, best) : std::min(guess, best));
            return isMax ? Real(key) > bar : Real(key) < bar;
        };
        const float* brickBounds = isMax ? p_.grid->maxData() : p_.grid->minData();
        const float* macroBounds = isMax ? p_.tables->macroMax.data() : p_.tables->macroMin.data();
        traverseBricks(
            c, count, [&](std::int64_t m) { return !beats(macroBounds[m]); },
            [&](std::int64_t b) { return !beats(brickBounds[b]); }, range);
        return n > 0 && (isMax ? best >= guess : best <= guess);
    }

    void projection(const Ctx& c, PixelOut& out, std::int64_t& samples, float* extremeHint) const {
        const bool isMax = p_.mode == RenderMode::Mip;
        const bool isMin = p_.mode == RenderMode::MinIp;
        Real best =
            isMax ? -std::numeric_limits<Real>::infinity() : std::numeric_limits<Real>::infinity();
        Real sum = 0;
        std::int64_t n = 0;
        auto sample = [&](std::int64_t i) {
            const Real v = value(at(c, sLattice(c, i)));
            ++n;
            if (isMax)
                best = std::max(best, v);
            if (isMin)
                best = std::min(best, v);
            sum += v;
            return true;
        };
        // A brick that cannot beat the running extreme is skipped (after the first sample).
        auto beats = [&](std::int64_t brick) {
            return n == 0 || (isMax && Real(p_.grid->maxValue(brick)) > best) ||
                   (isMin && Real(p_.grid->minValue(brick)) < best);
        };
        auto range = [&](std::int64_t i0, std::int64_t i1) {
            if constexpr (kFilter) {
                if (filter_ && (isMax || isMin)) {
                    // 8 values at a time (AVX2); the same per sample whatever the range.
                    const float o[3] = {c.o.x, c.o.y, c.o.z}, d[3] = {c.d.x, c.d.y, c.d.z};
                    // Lanes past the range's end hold the neutral value.
                    const __m256 neutral =
                        _mm256_set1_ps(isMax ? -std::numeric_limits<float>::infinity()
                                             : std::numeric_limits<float>::infinity());
                    const __m256 lane = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
                    __m256 extreme = _mm256_set1_ps(best);
                    for (std::int64_t i = i0; i < i1; i += 8) {
                        __m256 v = filter_->lanes(i, o, d, c.offset, c.dt).value;
                        const std::int64_t left = i1 - i;
                        if (left < 8) {
                            v = _mm256_blendv_ps(
                                neutral, v,
                                _mm256_cmp_ps(lane, _mm256_set1_ps(float(left)), _CMP_LT_OQ));
                        }
                        extreme = isMax ? _mm256_max_ps(v, extreme)
                                        : _mm256_min_ps(v, extreme);  // NaN keeps extreme
                        n += std::min<std::int64_t>(left, 8);
                    }
                    alignas(32) float e[8];
                    _mm256_store_ps(e, extreme);
                    for (float x : e) best = isMax ? std::max(best, x) : std::min(best, x);
                    return true;
                }
            }
            for (std::int64_t i = i0; i < i1; ++i) sample(i);
            return true;
        };
        const std::int64_t count = sampleCount(c);
        if (!p_.grid || !(isMax || isMin)) {
            range(0, count);
        } else if (extremeHint && std::isfinite(*extremeHint) &&
                   aboveGuess(c, count, isMax,
                              Real(*extremeHint) - Real(p_.guessMargin) * (isMax ? 1 : -1), best, n,
                              range)) {
            // Exact: the guess pass found a value beyond the guess.
        } else if (!extremeFirst(c, count, isMax, best, n, range)) {
            auto beatsMacro = [&](std::int64_t m) {
                return n == 0 || (isMax && Real(p_.tables->macroMax[std::size_t(m)]) > best) ||
                       (isMin && Real(p_.tables->macroMin[std::size_t(m)]) < best);
            };
            traverseBricks(
                c, count, [&](std::int64_t m) { return !beatsMacro(m); },
                [&](std::int64_t brick) { return !beats(brick); }, range);
        }
        if (n == 0) {
            // A chord shorter than the step: one sample at its middle.
            const Real v = value(at(c, c.len * Real(0.5)));
            n = 1;
            best = v;
            sum = v;
        }
        samples += n;
        out.value = double((isMax || isMin) ? best : sum / Real(n));
        if (extremeHint)
            *extremeHint = float(best);
    }

    struct Hit {
        Real s;
        std::size_t iso;
    };

    // Bisection for f(s) = value(s) - iso on [lo, hi] where the sign changes; returns s.
    bool refine(const Ctx& c, Real lo, Real hi, Real iso, Real& sHit, std::int64_t& samples) const {
        Real flo = value(at(c, lo)) - iso, fhi = value(at(c, hi)) - iso;
        samples += 2;
        if ((flo < Real(0)) == (fhi < Real(0)))
            return false;
        for (int k = 0; k < p_.bisectIterations; ++k) {
            const Real mid = Real(0.5) * (lo + hi);
            const Real fm = value(at(c, mid)) - iso;
            ++samples;
            if ((fm < Real(0)) == (flo < Real(0))) {
                lo = mid;
                flo = fm;
            } else {
                hi = mid;
                fhi = fm;
            }
        }
        sHit = flo != fhi ? lo + (hi - lo) * flo / (flo - fhi) : Real(0.5) * (lo + hi);
        return true;
    }

    void isosurface(const Ctx& c, PixelOut& out, std::int64_t& samples) const {
        Real r = 0, g = 0, b = 0, alpha = 0;
        const Real term = Real(p_.termination);
        Real prevS = 0;
        Real prevV = value(c.o);
        std::int64_t n = 1;
        Hit hits[8];
        for (std::int64_t i = 0;; ++i) {
            Real s = sLattice(c, i);
            bool last = false;
            if (!(s < c.len)) {
                s = c.len;  // close the last segment at the exit point
                last = true;
            }
            const V3 p = at(c, s);
            Real v;
            std::int64_t skipTo = -1;
            if (p_.grid && !last) {
                std::int64_t bx, by, bz;
                const std::int64_t brick = brickOf(p, bx, by, bz);
                if (p_.tables->brickEmpty[static_cast<std::size_t>(brick)]) {
                    // Any value in [min, max] has the brick's side of every iso value.
                    v = Real(0.5) *
                        (Real(p_.grid->minValue(brick)) + Real(p_.grid->maxValue(brick)));
                    skipTo = nextAfterBrick(c, i, bx, by, bz);
                } else {
                    v = value(p);
                    ++n;
                }
            } else {
                v = value(p);
                ++n;
            }
            // Surfaces crossed between prevS and s, front to back.
            int nHits = 0;
            for (std::size_t k = 0; k < p_.isos.size() && nHits < 8; ++k) {
                const Real iso = Real(p_.isos[k].value);
                if ((prevV < iso) != (v < iso)) {
                    Real sHit;
                    if (refine(c, prevS, s, iso, sHit, n))
                        hits[nHits++] = {sHit, k};
                }
            }
            for (int h = 1; h < nHits; ++h) {  // insertion sort by depth
                for (int k = h; k > 0 && hits[k].s < hits[k - 1].s; --k)
                    std::swap(hits[k], hits[k - 1]);
            }
            for (int h = 0; h < nHits && alpha < term; ++h) {
                const auto& lin = p_.isoLinear[hits[h].iso];
                V3 col{Real(lin[0]), Real(lin[1]), Real(lin[2])};
                if (p_.shading)
                    col = shadeWith(col, gradientWorld(at(c, hits[h].s)), c.light, Real(1e30));
                const Real w = (Real(1) - alpha) * Real(p_.isos[hits[h].iso].opacity);
                r += w * col.x;
                g += w * col.y;
                b += w * col.z;
                alpha += w;
            }
            if (alpha >= term || last)
                break;
            prevV = v;
            prevS = s;
            if (skipTo >= 0) {
                if (skipTo == std::numeric_limits<std::int64_t>::max()) {
                    // The rest of the ray is in empty bricks of the same sides: no crossing
                    // unless the exit sample differs, which the last segment checks.
                    i = std::numeric_limits<std::int64_t>::max() / 4;
                } else {
                    // Continue from the last lattice point inside the brick (same sides).
                    i = skipTo - 1;  // the loop's ++i lands on skipTo
                    prevS = std::min(c.len, sLattice(c, skipTo - 1));
                }
            }
        }
        samples += n;
        out.r = r;
        out.g = g;
        out.b = b;
        out.a = alpha;
    }

    static SimdShading simdShading(const Prepared& prep, const LutClassifier& cls) {
        SimdShading s;
        s.alpha = cls.alphaTable();
        s.rgb = cls.rgbTable();
        s.lower = cls.lower();
        s.invBin = cls.inverseBinWidth();
        s.last = cls.lastEntry();
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c)
                s.gradientWorldFromIndex[r][c] = float(prep.gradientWorldFromIndex.m[r][c]);
        }
        s.shading = prep.shading;
        s.ambient = float(prep.ambient);
        s.diffuse = float(prep.diffuse);
        s.specular = float(prep.specular);
        s.specularTable = prep.tables->specularTable.data();
        s.specularTableSize = AppearanceTables::kSpecularTableSize;
        return s;
    }

    const Prepared& p_;
    GridSampler<T, Real> s_;
    struct NoFilter {};
    std::optional<std::conditional_t<kFilter, SimdFilter<T>, NoFilter>> filter_;
    // Shades the filter's visible lanes (LutClassifier, no gradient opacity).
    std::conditional_t<kFilter, SimdShading, NoFilter> shading_;
    std::optional<std::conditional_t<kFilter, SimdShader<T>, NoFilter>> shader_;
    const Cls& cls_;
    Real g_[3][3];
    Level brickLevel_, macroLevel_;  // cell edges of the bricks and the coarse cells (voxels)
    double invDt_ = 1;               // 1 / the sample distance (as the rays' float step)
    Vec3i nb_{1, 1, 1};
};

}  // namespace lucent::render
