#include <lucent/mpr/reslice.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "grid_sampler.h"

namespace lucent::mpr {

namespace {

// The image grid: pixel (x, y) is at index position start + x * du + y * dv (+ s * dn through
// a slab, s = 0 .. nSlab-1).
struct SamplingGrid {
    Vec3d start, du, dv, dn;
    int nSlab = 1;
};

// The pixels [begin, end) of a row (start + x * step) whose positions pass grid.inside():
// clipped analytically against the box, then nudged so the ends agree with the inside test.
template <class T>
std::pair<int, int> insideSpan(const detail::Grid<T>& grid,
                               const Vec3d& start,
                               const Vec3d& step,
                               int width) {
    double t0 = 0, t1 = double(width - 1);
    for (int a = 0; a < 3; ++a) {
        const double lo = grid.lo, hi = grid.hi[a];
        if (std::abs(step[a]) < 1e-300) {
            if (start[a] < lo || start[a] > hi)
                return {0, 0};
            continue;
        }
        double ta = (lo - start[a]) / step[a], tb = (hi - start[a]) / step[a];
        if (ta > tb)
            std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    if (!(t0 <= t1 + 1))
        return {0, 0};
    int begin = int(std::clamp(std::ceil(t0), 0.0, double(width)));
    int end = int(std::clamp(std::floor(t1) + 1, 0.0, double(width)));
    auto in = [&](int x) {
        const Vec3d p = start + step * double(x);
        return grid.inside(p.x, p.y, p.z);
    };
    while (begin > 0 && in(begin - 1)) --begin;
    while (begin < end && !in(begin)) ++begin;
    while (end < width && end >= begin && in(end)) ++end;
    while (end > begin && !in(end - 1)) --end;
    return {begin, std::max(begin, end)};
}

template <class T, SliceInterpolation I>
void resliceRow(const detail::Grid<T>& grid,
                const SamplingGrid& g,
                SlabMode mode,
                int width,
                int y,
                float background,
                float* out,
                std::uint8_t* mask) {
    const Vec3d rowStart = g.start + g.dv * double(y);
    if (g.nSlab == 1) {
        // Thin slice: the pixels inside the voxel box form one interval of the row.
        const auto [xBegin, xEnd] = insideSpan(grid, rowStart, g.du, width);
        std::fill(out, out + xBegin, background);
        std::fill(mask, mask + xBegin, std::uint8_t(0));
        for (int x = xBegin; x < xEnd; ++x) {
            const Vec3d p = rowStart + g.du * double(x);
            out[x] = grid.template sample<I>(p.x, p.y, p.z);
            mask[x] = 1;
        }
        std::fill(out + xEnd, out + width, background);
        std::fill(mask + xEnd, mask + width, std::uint8_t(0));
        return;
    }
    for (int x = 0; x < width; ++x) {
        const Vec3d p = rowStart + g.du * double(x);
        float best = mode == SlabMode::Mip ? -std::numeric_limits<float>::infinity()
                                           : std::numeric_limits<float>::infinity();
        double sum = 0;
        int count = 0;
        for (int s = 0; s < g.nSlab; ++s) {
            const Vec3d q = p + g.dn * double(s);
            if (!grid.inside(q.x, q.y, q.z))
                continue;
            const float value = grid.template sample<I>(q.x, q.y, q.z);
            ++count;
            if (mode == SlabMode::Mip) {
                best = std::max(best, value);
            } else if (mode == SlabMode::MinIp) {
                best = std::min(best, value);
            } else {
                sum += double(value);
            }
        }
        if (count == 0) {
            out[x] = background;
            mask[x] = 0;
        } else {
            out[x] = mode == SlabMode::Mean ? float(sum / double(count)) : best;
            mask[x] = 1;
        }
    }
}

Result<void> checkImageSize(double width, double height) {
    if (!(width >= 1 && height >= 1 && width <= kMaxSliceSide && height <= kMaxSliceSide &&
          width * height <= double(kMaxSlicePixels))) {
        char msg[200];
        std::snprintf(
            msg, sizeof msg,
            "the slice would be %.0fx%.0f pixels; the limit is %d per side and %lld in all "
            "(use a larger pixel spacing)",
            width, height, kMaxSliceSide, (long long)kMaxSlicePixels);
        return makeError(ErrorCode::InvalidArgument, msg);
    }
    return {};
}

double minSpacing(const VolumeGeometry& geometry) {
    return std::min({geometry.spacingMm.x, geometry.spacingMm.y, geometry.spacingMm.z});
}

}  // namespace

const char* toString(SliceInterpolation interpolation) {
    switch (interpolation) {
        case SliceInterpolation::Nearest:
            return "nearest";
        case SliceInterpolation::Linear:
            return "linear";
        case SliceInterpolation::Cubic:
            return "cubic";
    }
    return "linear";
}

std::optional<SliceInterpolation> sliceInterpolationFromString(std::string_view name) {
    if (name == "nearest")
        return SliceInterpolation::Nearest;
    if (name == "linear" || name == "trilinear")
        return SliceInterpolation::Linear;
    if (name == "cubic")
        return SliceInterpolation::Cubic;
    return std::nullopt;
}

const char* toString(SlabMode mode) {
    switch (mode) {
        case SlabMode::Mip:
            return "mip";
        case SlabMode::MinIp:
            return "minip";
        case SlabMode::Mean:
            return "mean";
    }
    return "mip";
}

std::optional<SlabMode> slabModeFromString(std::string_view name) {
    if (name == "mip")
        return SlabMode::Mip;
    if (name == "minip")
        return SlabMode::MinIp;
    if (name == "mean" || name == "average")
        return SlabMode::Mean;
    return std::nullopt;
}

double inPlaneSpacingMm(const VolumeGeometry& geometry, const Vec3d& normal) {
    int along = 0;
    double best = -1;
    for (int c = 0; c < 3; ++c) {
        const double w = std::abs(dot(geometry.direction.col(c), normal));
        if (w > best) {
            best = w;
            along = c;
        }
    }
    double s = std::numeric_limits<double>::max();
    for (int c = 0; c < 3; ++c) {
        if (c != along)
            s = std::min(s, geometry.spacingMm[c]);
    }
    return s;
}

Result<SliceImage> reslice(const Volume& volume,
                           const Plane& plane,
                           const ResliceOptions& options) {
    const VolumeGeometry& geometry = volume.geometry();
    if (volume.voxelCount() <= 0 || volume.bytes().empty()) {
        return makeError(ErrorCode::InvalidArgument, "cannot reslice an empty volume");
    }
    if (!std::isfinite(options.pixelSpacingMm) || options.pixelSpacingMm < 0) {
        return makeError(ErrorCode::InvalidArgument,
                         "pixel spacing must be a positive number of mm");
    }
    if (options.width < 0 || options.height < 0 || (options.width == 0) != (options.height == 0)) {
        return makeError(ErrorCode::InvalidArgument,
                         "image size must give both width and height, positive");
    }
    if (!std::isfinite(options.slabThicknessMm) || options.slabThicknessMm < 0) {
        return makeError(ErrorCode::InvalidArgument,
                         "slab thickness must be a non-negative number of mm");
    }
    if (options.background && !std::isfinite(*options.background)) {
        return makeError(ErrorCode::InvalidArgument, "background value must be finite");
    }
    const std::optional<PlaneExtent> extent = planeExtent(plane, geometry);
    if (!extent) {
        const Interval span = volumeSpanAlong(geometry, plane.originMm, plane.normal);
        char msg[200];
        std::snprintf(msg, sizeof msg,
                      "the plane misses the volume (the volume lies %.2f .. %.2f mm from it along "
                      "the normal)",
                      span.lower, span.upper);
        return makeError(ErrorCode::InvalidArgument, msg);
    }

    const double ps = options.pixelSpacingMm > 0 ? options.pixelSpacingMm
                                                 : inPlaneSpacingMm(geometry, plane.normal);
    double width = options.width, height = options.height;
    double u0 = 0, v0 = 0;  // plane coordinates of pixel (0, 0)'s centre
    if (options.width > 0) {
        u0 = -0.5 * (width - 1) * ps;
        v0 = -0.5 * (height - 1) * ps;
    } else {
        const double eu = extent->uMax - extent->uMin, ev = extent->vMax - extent->vMin;
        width = std::max(1.0, std::ceil(eu / ps - 1e-6));
        height = std::max(1.0, std::ceil(ev / ps - 1e-6));
        // Centre the pixel grid on the extent; pixel centres fall on voxel centres when the
        // plane is aligned with the grid and ps equals the voxel spacing.
        u0 = extent->uMin - 0.5 * (width * ps - eu) + 0.5 * ps;
        v0 = extent->vMin - 0.5 * (height * ps - ev) + 0.5 * ps;
    }
    LUCENT_TRY(checkImageSize(width, height));

    SliceImage image;
    image.width = int(width);
    image.height = int(height);
    image.background = float(options.background ? *options.background : volume.range().min);
    image.geometry.originMm = plane.originMm + plane.u * u0 + plane.v * v0;
    image.geometry.u = plane.u;
    image.geometry.v = plane.v;
    image.geometry.normal = plane.normal;
    image.geometry.pixelSpacingMm = ps;
    image.geometry.planar = true;

    const Affine3 indexFromWorld = volume.indexFromWorld();
    SamplingGrid g;
    g.du = indexFromWorld.applyToVector(plane.u * ps);
    g.dv = indexFromWorld.applyToVector(plane.v * ps);
    Vec3d startWorld = image.geometry.originMm;
    if (options.slabThicknessMm > 0) {
        // Clip the slab [-T/2, T/2] along the normal to the volume's span.
        const Interval span = volumeSpanAlong(geometry, plane.originMm, plane.normal);
        const double a = std::max(-0.5 * options.slabThicknessMm, span.lower);
        const double b = std::min(0.5 * options.slabThicknessMm, span.upper);
        // Steps of at most half the smallest spacing that divide the voxel spacing along the
        // normal, anchored on the plane: for a plane through voxel centres of an axis-aligned
        // grid every sample along the normal lands on a voxel centre or between two.
        const Vec3d dn1 = indexFromWorld.applyToVector(plane.normal);
        const double alongMm = 1.0 / std::max({std::abs(dn1.x), std::abs(dn1.y), std::abs(dn1.z)});
        const double maxStep = 0.5 * minSpacing(geometry);
        const double step = alongMm / std::ceil(alongMm / maxStep - 1e-9);
        const double s0 = std::ceil(a / step - 1e-9), s1 = std::floor(b / step + 1e-9);
        if (s1 > s0) {
            // The step follows the voxel spacing, so a thick slab through a finely sampled
            // volume is pixels x steps of work: bound the product, not only the steps.
            const double samples = (s1 - s0 + 1) * width * height;
            if (s1 - s0 + 1 > 1e6 || samples > double(kMaxSlabSamples)) {
                char msg[240];
                std::snprintf(msg, sizeof msg,
                              "the slab needs %.0f samples along the normal for each of %.0fx%.0f "
                              "pixels (%.3g in all); the limit is %lld (use a thinner slab or a "
                              "larger pixel spacing)",
                              s1 - s0 + 1, width, height, samples, (long long)kMaxSlabSamples);
                return makeError(ErrorCode::InvalidArgument, msg);
            }
            g.nSlab = int(s1 - s0) + 1;
            g.dn = dn1 * step;
            startWorld += plane.normal * (s0 * step);
        }
    }
    g.start = indexFromWorld.apply(startWorld);

    const std::size_t nPixels = std::size_t(image.width) * std::size_t(image.height);
    image.values.assign(nPixels, image.background);
    image.mask.assign(nPixels, 0);
    const float background = image.background;
    const SlabMode mode = options.slabMode;
    detail::withGrid(volume, options.interpolation, [&]<SliceInterpolation I>(const auto& grid) {
        parallelFor(
            image.height,
            [&](std::int64_t y) {
                const std::size_t offset = std::size_t(y) * std::size_t(image.width);
                resliceRow<typename std::decay_t<decltype(grid)>::value_type, I>(
                    grid, g, mode, image.width, int(y), background, image.values.data() + offset,
                    image.mask.data() + offset);
            },
            options.threads);
    });
    return image;
}

}  // namespace lucent::mpr
