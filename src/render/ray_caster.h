// Private to the render module: one ray through the scene: the volume's (cropped, clipped)
// box, the orthogonal planes, and the kernel of the render mode over the part inside. The
// kernels are templates over the arithmetic type (float for renders, double for the
// reference), the voxel type and the classifier (baked lookup table or exact transfer
// functions).
#pragma once

#include <lucent/render/scene.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "render/block_pass.h"
#include "render/composite.h"
#include "render/isa.h"
#include "render/isosurface.h"
#include "render/prepared.h"
#include "render/projection.h"
#include "render/ray_march.h"
#include "render/segment_field.h"

namespace lucent::render::LUCENT_ISA {

template <class Real, class T, class Cls>
class RayCaster {
public:
    using V3 = Vec3<Real>;

    RayCaster(const Prepared& prep, const T* data, const Cls& cls) : m_(prep, data, cls) {}

    // extremeHint (MIP / MinIP, may be null): in, the neighbouring pixel's value as a guess;
    // out, this pixel's value.
    // seed (out-of-core blocks, Prepared::block): the pixel's state from the blocks in front.
    PixelOut trace(const Ray& ray,
                   double offset,
                   std::int64_t& samples,
                   float* extremeHint = nullptr,
                   const PixelOut* seed = nullptr) const {
        if (m_.prep.block)
            return traceBlock(ray, offset, samples, extremeHint, seed ? *seed : PixelOut{});
        PixelOut out;
        double t0 = 0, t1 = 0;
        const Vec3d oI = m_.prep.indexFromWorld.apply(ray.origin);
        const Vec3d dI = m_.prep.indexFromWorld.applyToVector(ray.direction);
        double invD[3] = {0, 0, 0};
        if (!clipToBox(ray, oI, dI, m_.prep.boxLower, m_.prep.boxUpper, t0, t1, invD))
            return out;
        // Orthogonal planes: the nearest one ends the volume part of the ray, and its grey is
        // composited behind whatever the volume contributed in front of it.
        PlaneHit plane;
        if (m_.prep.slicePlanes) {
            plane = nearestPlane(ray, t0);
            if (!m_.prep.slicePlanes->volume)
                t1 = t0;
            t1 = std::min(t1, plane.t);
        }
        if (m_.prep.segments) {
            castWithSegments(ray, oI, dI, invD, t0, t1, offset, out, samples);
        } else if (t1 > t0) {
            castVolume(ray, oI, dI, invD, t0, t1, offset, out, samples, extremeHint);
        }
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
    // The ray's range [t0, t1] (world mm) inside the index-space box [lower, upper] (o, d: the
    // ray in index space) and the clip planes, and the inverse index direction the brick walks
    // use; false when the ray misses the box or a plane cuts it away whole. The range may be
    // empty (t1 <= t0) when true.
    bool clipToBox(const Ray& ray,
                   const Vec3d& o,
                   const Vec3d& d,
                   const Vec3d& lower,
                   const Vec3d& upper,
                   double& t0,
                   double& t1,
                   double (&invD)[3]) const {
        t0 = m_.prep.parallel ? -std::numeric_limits<double>::infinity() : 0.0;
        t1 = std::numeric_limits<double>::infinity();
        for (int a = 0; a < 3; ++a) {
            if (std::abs(d[a]) < 1e-12) {
                if (o[a] < lower[a] || o[a] > upper[a])
                    return false;
                if (d[a] != 0.0)
                    invD[a] = 1.0 / d[a];
                continue;
            }
            invD[a] = 1.0 / d[a];
            double ta = (lower[a] - o[a]) * invD[a], tb = (upper[a] - o[a]) * invD[a];
            if (ta > tb)
                std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
        }
        for (const ClipPlane& plane : m_.prep.planes) {
            const double side = dot(ray.origin - plane.pointMm, plane.normal);
            const double dn = dot(ray.direction, plane.normal);
            if (std::abs(dn) < 1e-12) {
                if (side < 0)
                    return false;
                continue;
            }
            const double t = -side / dn;
            if (dn > 0) {
                t0 = std::max(t0, t);
            } else {
                t1 = std::min(t1, t);
            }
        }
        return true;
    }

    // One block of an out-of-core render: the whole volume's ray and lattice (as trace()
    // computes them for the whole volume), cast over the samples the block owns. Isosurfaces
    // also take the segment from the sample before the first owned one, and the last block
    // the segment to the exit point, so every segment between samples is searched once.
    PixelOut traceBlock(const Ray& ray,
                        double offset,
                        std::int64_t& samples,
                        float* extremeHint,
                        PixelOut out) const {
        const BlockPass& bp = *m_.prep.block;
        const bool projection = m_.prep.mode == RenderMode::Mip ||
                                m_.prep.mode == RenderMode::MinIp ||
                                m_.prep.mode == RenderMode::Average;
        if (!projection && out.a >= m_.prep.termination)
            return out;
        double t0 = 0, t1 = 0;
        const Vec3d oG = bp.indexFromWorld.apply(ray.origin);
        const Vec3d dI = bp.indexFromWorld.applyToVector(ray.direction);
        double invD[3] = {0, 0, 0};
        if (!clipToBox(ray, oG, dI, bp.boxLower, bp.boxUpper, t0, t1, invD))
            return out;
        if (!(t1 > t0))
            return out;
        // The whole ray's float lattice, as RayMarch::sampleCount counts it.
        const Real len = Real(t1 - t0), dt = Real(m_.prep.stepMm), off = Real(offset);
        const auto sAt = [&](std::int64_t k) { return (Real(k) + off) * dt; };
        auto n = static_cast<std::int64_t>(std::ceil(double(len) * m_.invDt - double(off)));
        n = std::max<std::int64_t>(n, 0);
        while (n > 0 && !(sAt(n - 1) < len)) --n;
        while (sAt(n) < len) ++n;
        const Vec3d entryG = oG + dI * t0;
        const int ax = bp.axis;
        // Sample k's coordinate along the axis (k = n: the exit point); a projection's ray with
        // no sample takes one at its middle.
        const auto coord = [&](std::int64_t k) {
            const double s = n == 0 ? 0.5 * double(len) : k < n ? double(sAt(k)) : double(len);
            return entryG[ax] + dI[ax] * s;
        };
        const auto owned = [&](std::int64_t k) {
            const double x = coord(k);
            return x >= bp.ownedLower && x < bp.ownedUpper;
        };
        // The owned samples are consecutive: [kA, kB) within [0, n].
        const bool up = dI[ax] > 0;
        const auto firstWhere = [&](auto&& pred) {
            std::int64_t lo = 0, hi = n + 1;
            while (lo < hi) {
                const std::int64_t mid = lo + (hi - lo) / 2;
                if (pred(mid))
                    hi = mid;
                else
                    lo = mid + 1;
            }
            return lo;
        };
        std::int64_t kA = 0, kB = 0;
        if (dI[ax] == 0.0) {
            kB = owned(0) ? n + 1 : 0;
        } else if (up) {
            kA = firstWhere([&](std::int64_t k) { return coord(k) >= bp.ownedLower; });
            kB = firstWhere([&](std::int64_t k) { return coord(k) >= bp.ownedUpper; });
        } else {
            kA = firstWhere([&](std::int64_t k) { return coord(k) < bp.ownedUpper; });
            kB = firstWhere([&](std::int64_t k) { return coord(k) < bp.ownedLower; });
        }
        const bool iso = m_.prep.mode == RenderMode::Isosurface;
        // Composite and projections take the owned lattice samples (n itself is the exit).
        if (!iso)
            kB = std::min(kB, n == 0 ? std::int64_t(1) : n);
        if (kB <= kA)
            return out;
        const Vec3d shift = bp.shift;
        const auto local = [&](double s) { return entryG + dI * s - shift; };
        const Real cue0 = Real(t0 - m_.prep.depthCueNearMm);
        PixelOut piece = projection ? PixelOut{} : out;
        if (n == 0 || (kA == 0 && (iso ? kB == n + 1 : kB == n))) {
            // The whole ray in this block: exactly as the in-memory render casts it.
            castSegment(ray, local(0), dI, invD, len, off, cue0, piece, samples, extremeHint);
        } else {
            // The segment starts at the sample before kA (or the entry): local lattice
            // (i + 1) * step for global sample kA + i.
            const Real s0 = kA == 0 ? Real(0) : sAt(kA - 1);
            const Real o0 = kA == 0 ? off : Real(1);
            const std::int64_t first = kA == 0 ? 0 : kA - 1;
            Real lenB;
            if (iso) {
                lenB = kB == n + 1 ? Real(double(len) - double(s0))
                                   : (kA == 0 ? sAt(kB - 1) : Real(kB - kA) * dt);
            } else {
                lenB = (Real(kB - first) - Real(0.5) + (kA == 0 ? off : Real(0))) * dt;
            }
            castSegment(ray, local(double(s0)), dI, invD, lenB, o0, Real(double(cue0) + double(s0)),
                        piece, samples, extremeHint);
        }
        if (!projection)
            return piece;
        // Projections: the block's extreme against the blocks' so far.
        const bool better =
            !out.hit ||
            (m_.prep.mode == RenderMode::MinIp ? piece.value < out.value : piece.value > out.value);
        return better ? piece : out;
    }

    struct PlaneHit {
        bool hit = false;
        double t = std::numeric_limits<double>::infinity();
        double linearGrey = 0;
    };

    PlaneHit nearestPlane(const Ray& ray, double tMin) const {
        PlaneHit best;
        const OrthogonalPlanes& op = *m_.prep.slicePlanes;
        const double lo = -0.5 - 1e-9;
        for (int a = 0; a < 3; ++a) {
            if (std::abs(ray.direction[a]) < 1e-12)
                continue;
            const double t = (op.pointMm[a] - ray.origin[a]) / ray.direction[a];
            if (!(t >= tMin) || !(t < best.t))
                continue;
            const Vec3d pI = m_.prep.indexFromWorld.apply(ray.origin + ray.direction * t);
            bool inside = true;
            for (int b = 0; b < 3; ++b)
                inside = inside && pI[b] >= lo && pI[b] <= double(m_.prep.dims[b]) - 0.5 + 1e-9;
            if (!inside)
                continue;
            best.hit = true;
            best.t = t;
            const auto clampTo = [&](double x, int b) {
                return std::clamp(x, 0.0, double(m_.prep.dims[b] - 1));
            };
            const double v =
                double(m_.sampler.sample(Real(clampTo(pI.x, 0)), Real(clampTo(pI.y, 1)),
                                         Real(clampTo(pI.z, 2)), Interpolation::Trilinear));
            const double w = op.window.upper - op.window.lower;
            const double grey = std::clamp(
                w > 0 ? (v - op.window.lower) / w : (v >= op.window.upper ? 1.0 : 0.0), 0.0, 1.0);
            best.linearGrey = transfer::srgbToLinear(grey);
        }
        return best;
    }

    // Segments: the volume is cast in pieces between the segment surfaces, weighted by the
    // anatomy opacity, and each surface is composited behind the piece in front of it; an
    // opaque surface ends the ray (the segments' own early termination). Each layer keeps its
    // next hit; the nearest is drawn, and only that layer searches again, past the labels it
    // entered (another layer's surface inside them still shows).
    void castWithSegments(const Ray& ray,
                          const Vec3d& oI,
                          const Vec3d& dI,
                          const double invD[3],
                          double t0,
                          double t1,
                          double offset,
                          PixelOut& out,
                          std::int64_t& samples) const {
        const SegmentFrames& seg = *m_.prep.segments;
        const double k = seg.anatomyOpacity;
        auto under = [&out](double r, double g, double b, double a) {
            const double w = 1 - out.a;
            out.r += w * r;
            out.g += w * g;
            out.b += w * b;
            out.a += w * a;
        };
        const std::size_t layers = std::min(seg.layers.size(), std::size_t(kMaxSegmentLayers));
        std::array<std::optional<SegmentHit>, kMaxSegmentLayers> next;
        for (std::size_t i = 0; i < layers; ++i)
            next[i] = seg.layers[i].field->nextHit(ray, t0, t1, offset);
        double tCur = t0;
        for (int drawn = 0; drawn < kMaxSegmentHits; ++drawn) {
            std::size_t nearest = layers;
            for (std::size_t i = 0; i < layers; ++i) {
                if (next[i] && (nearest == layers || next[i]->t < next[nearest]->t))
                    nearest = i;
            }
            const double tEnd = nearest < layers ? next[nearest]->t : t1;
            if (k > 0 && tEnd > tCur) {
                PixelOut piece;
                castVolume(ray, oI, dI, invD, tCur, tEnd, offset, piece, samples, nullptr);
                under(k * piece.r, k * piece.g, k * piece.b, k * piece.a);
                out.hit = out.hit || piece.hit;
            }
            if (nearest == layers)
                break;
            const SegmentFrame& layer = seg.layers[nearest];
            const SegmentHit hit = *next[nearest];
            const auto c = layer.shade(hit, ray.direction);
            under(c[0], c[1], c[2], c[3]);
            out.hit = true;
            if (out.a >= m_.prep.termination)
                break;
            const double exit = layer.field->exitAfter(ray, hit.t, t1);
            tCur = std::max(tCur, exit);
            next[nearest] = layer.field->nextHit(ray, exit, t1, offset);
        }
    }
    static constexpr int kMaxSegmentHits = 16;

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
        castSegment(ray, oI + dI * t0, dI, invD, Real(t1 - t0), Real(offset),
                    Real(t0 - m_.prep.depthCueNearMm), out, samples, extremeHint);
    }

    // The samples at entry + dI * (i + offset) * step for (i + offset) * step < len.
    void castSegment(const Ray& ray,
                     const Vec3d& entry,
                     const Vec3d& dI,
                     const double invD[3],
                     Real len,
                     Real offset,
                     Real cueStart,
                     PixelOut& out,
                     std::int64_t& samples,
                     float* extremeHint) const {
        out.hit = true;
        RaySegment<Real> c;
        c.o = V3(Real(entry.x), Real(entry.y), Real(entry.z));
        c.walk.o = entry;
        c.walk.d = dI;
        for (int a = 0; a < 3; ++a) c.walk.invD[a] = invD[a];
        c.d = V3(Real(dI.x), Real(dI.y), Real(dI.z));
        c.len = len;
        c.dt = Real(m_.prep.stepMm);
        c.offset = offset;
        c.light = V3(Real(-ray.direction.x), Real(-ray.direction.y), Real(-ray.direction.z));
        c.invDt = m_.invDt;
        c.eps = 1e-3 + 0.01 * double(c.dt);
        c.cueStart = cueStart;
        switch (m_.prep.mode) {
            case RenderMode::Composite:
                CompositeRay<Real, T, Cls>(m_, c).run(out, samples);
                break;
            case RenderMode::Mip:
            case RenderMode::MinIp:
            case RenderMode::Average:
                ProjectionRay<Real, T, Cls>(m_, c).run(out, samples, extremeHint);
                break;
            case RenderMode::Isosurface:
                IsosurfaceRay<Real, T, Cls>(m_, c).run(out, samples);
                break;
        }
    }

    RayMarch<Real, T, Cls> m_;
};

}  // namespace lucent::render::LUCENT_ISA
