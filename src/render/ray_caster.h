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
    PixelOut trace(const Ray& ray,
                   double offset,
                   std::int64_t& samples,
                   float* extremeHint = nullptr) const {
        PixelOut out;
        double t0 = m_.prep.parallel ? -std::numeric_limits<double>::infinity() : 0.0;
        double t1 = std::numeric_limits<double>::infinity();
        const Vec3d oI = m_.prep.indexFromWorld.apply(ray.origin);
        const Vec3d dI = m_.prep.indexFromWorld.applyToVector(ray.direction);
        // Slabs of the (cropped) box in index space; t stays in world mm along the ray. The
        // inverse direction serves the brick walks too.
        double invD[3] = {0, 0, 0};
        for (int a = 0; a < 3; ++a) {
            if (std::abs(dI[a]) < 1e-12) {
                if (oI[a] < m_.prep.boxLower[a] || oI[a] > m_.prep.boxUpper[a])
                    return out;
                if (dI[a] != 0.0)
                    invD[a] = 1.0 / dI[a];
                continue;
            }
            invD[a] = 1.0 / dI[a];
            double ta = (m_.prep.boxLower[a] - oI[a]) * invD[a],
                   tb = (m_.prep.boxUpper[a] - oI[a]) * invD[a];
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
        out.hit = true;
        RaySegment<Real> c;
        const Vec3d entry = oI + dI * t0;
        c.o = V3(Real(entry.x), Real(entry.y), Real(entry.z));
        c.walk.o = entry;
        c.walk.d = dI;
        for (int a = 0; a < 3; ++a) c.walk.invD[a] = invD[a];
        c.d = V3(Real(dI.x), Real(dI.y), Real(dI.z));
        c.len = Real(t1 - t0);
        c.dt = Real(m_.prep.stepMm);
        c.offset = Real(offset);
        c.light = V3(Real(-ray.direction.x), Real(-ray.direction.y), Real(-ray.direction.z));
        c.invDt = m_.invDt;
        c.eps = 1e-3 + 0.01 * double(c.dt);
        c.cueStart = Real(t0 - m_.prep.depthCueNearMm);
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
