// Straightened curved planar reformation along a polyline.
#include <lucent/mpr/reslice.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "grid_sampler.h"

namespace lucent::mpr {

namespace {

struct PathSample {
    Vec3d pointMm;
    Vec3d tangent;
    Vec3d cross;
};

// Points every `stepMm` of arc length along the polyline (first point included; the last
// vertex when the length is a multiple of the step), with the tangent of the segment they lie on.
std::vector<PathSample> resamplePath(const std::vector<Vec3d>& points, double stepMm) {
    std::vector<double> cumulative(points.size(), 0.0);
    for (std::size_t i = 1; i < points.size(); ++i) {
        cumulative[i] = cumulative[i - 1] + length(points[i] - points[i - 1]);
    }
    const double total = cumulative.back();
    const auto rows = std::size_t(std::floor(total / stepMm + 1e-9)) + 1;
    std::vector<PathSample> samples(rows);
    std::size_t segment = 0;
    for (std::size_t r = 0; r < rows; ++r) {
        const double s = std::min(double(r) * stepMm, total);
        while (segment + 2 < points.size() && cumulative[segment + 1] < s) ++segment;
        const double segLen = cumulative[segment + 1] - cumulative[segment];
        const double t = std::clamp((s - cumulative[segment]) / segLen, 0.0, 1.0);
        const Vec3d dir = (points[segment + 1] - points[segment]) / segLen;
        samples[r].pointMm = points[segment] + (points[segment + 1] - points[segment]) * t;
        samples[r].tangent = dir;
    }
    return samples;
}

// Rotation-minimising frames by double reflection (Wang, Juettler, Zheng, Liu 2008).
void propagateFrames(std::vector<PathSample>& samples) {
    const Vec3d t0 = samples[0].tangent;
    const Vec3d reference = std::abs(t0.x) > 0.9 ? Vec3d{0, 1, 0} : Vec3d{1, 0, 0};
    samples[0].cross = normalize(reference - t0 * dot(reference, t0));
    for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
        Vec3d r = samples[i].cross;
        Vec3d t = samples[i].tangent;
        const Vec3d v1 = samples[i + 1].pointMm - samples[i].pointMm;
        const double c1 = dot(v1, v1);
        if (c1 > 1e-18) {
            r = r - v1 * (2.0 / c1 * dot(v1, r));
            t = t - v1 * (2.0 / c1 * dot(v1, t));
        }
        const Vec3d v2 = samples[i + 1].tangent - t;
        const double c2 = dot(v2, v2);
        if (c2 > 1e-18)
            r = r - v2 * (2.0 / c2 * dot(v2, r));
        // Re-orthogonalise against rounding drift.
        const Vec3d tn = samples[i + 1].tangent;
        samples[i + 1].cross = normalize(r - tn * dot(r, tn));
    }
}

std::string pointText(const Vec3d& p) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", p.x, p.y, p.z);
    return buf;
}

}  // namespace

Result<SliceImage> curvedReformat(const Volume& volume,
                                  std::span<const Vec3d> pathMm,
                                  const CurvedOptions& options) {
    const VolumeGeometry& geometry = volume.geometry();
    if (volume.voxelCount() <= 0 || volume.bytes().empty()) {
        return makeError(ErrorCode::InvalidArgument, "cannot reslice an empty volume");
    }
    if (!std::isfinite(options.pixelSpacingMm) || options.pixelSpacingMm < 0) {
        return makeError(ErrorCode::InvalidArgument,
                         "pixel spacing must be a positive number of mm");
    }
    if (!std::isfinite(options.widthMm) || options.widthMm < 0) {
        return makeError(ErrorCode::InvalidArgument, "curve width must be a positive number of mm");
    }
    if (options.background && !std::isfinite(*options.background)) {
        return makeError(ErrorCode::InvalidArgument, "background value must be finite");
    }
    if (pathMm.size() < 2) {
        return makeError(
            ErrorCode::InvalidArgument,
            "the curve has " + std::to_string(pathMm.size()) + " point(s); it needs at least 2");
    }
    const Affine3 indexFromWorld = volume.indexFromWorld();
    const detail::Grid<std::uint8_t> bounds(nullptr, geometry.dims);
    std::vector<Vec3d> points;
    for (std::size_t i = 0; i < pathMm.size(); ++i) {
        const Vec3d& p = pathMm[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            return makeError(ErrorCode::InvalidArgument,
                             "curve point " + std::to_string(i) + " is not finite");
        }
        const Vec3d q = indexFromWorld.apply(p);
        if (!bounds.inside(q.x, q.y, q.z)) {
            return makeError(ErrorCode::InvalidArgument, "curve point " + std::to_string(i) + " " +
                                                             pointText(p) +
                                                             " mm is outside the volume");
        }
        if (points.empty() || length(p - points.back()) > 1e-9)
            points.push_back(p);
    }
    if (points.size() < 2) {
        return makeError(ErrorCode::InvalidArgument,
                         "the curve has fewer than 2 distinct points (zero length)");
    }

    const double ps =
        options.pixelSpacingMm > 0
            ? options.pixelSpacingMm
            : std::min({geometry.spacingMm.x, geometry.spacingMm.y, geometry.spacingMm.z});
    const double widthMm = options.widthMm > 0 ? options.widthMm : 60.0;
    double totalMm = 0;
    for (std::size_t i = 1; i < points.size(); ++i) totalMm += length(points[i] - points[i - 1]);
    const double width = std::max(1.0, std::round(widthMm / ps));
    const double height = std::floor(totalMm / ps + 1e-9) + 1;
    if (!(width <= kMaxSliceSide && height <= kMaxSliceSide &&
          width * height <= double(kMaxSlicePixels))) {
        char msg[200];
        std::snprintf(msg, sizeof msg,
                      "the curved reformat would be %.0fx%.0f pixels; the limit is %d per side "
                      "(use a larger pixel spacing)",
                      width, height, kMaxSliceSide);
        return makeError(ErrorCode::InvalidArgument, msg);
    }

    std::vector<PathSample> samples = resamplePath(points, ps);
    propagateFrames(samples);

    SliceImage image;
    image.width = int(width);
    image.height = int(samples.size());
    image.background = float(options.background ? *options.background : volume.range().min);
    const double firstOffset = -0.5 * (width - 1) * ps;
    image.geometry.originMm = samples[0].pointMm + samples[0].cross * firstOffset;
    image.geometry.u = samples[0].cross;
    image.geometry.v = samples[0].tangent;
    image.geometry.normal = cross(samples[0].cross, samples[0].tangent);
    image.geometry.pixelSpacingMm = ps;
    image.geometry.planar = std::all_of(samples.begin(), samples.end(), [&](const PathSample& s) {
        return length(s.tangent - samples[0].tangent) < 1e-9 &&
               length(s.cross - samples[0].cross) < 1e-9;
    });

    const std::size_t nPixels = std::size_t(image.width) * std::size_t(image.height);
    image.values.assign(nPixels, image.background);
    image.mask.assign(nPixels, 0);
    detail::withGrid(volume, options.interpolation, [&]<SliceInterpolation I>(const auto& grid) {
        parallelFor(
            image.height,
            [&](std::int64_t y) {
                const PathSample& s = samples[std::size_t(y)];
                const Vec3d start = indexFromWorld.apply(s.pointMm + s.cross * firstOffset);
                const Vec3d step = indexFromWorld.applyToVector(s.cross * ps);
                const std::size_t offset = std::size_t(y) * std::size_t(image.width);
                for (int x = 0; x < image.width; ++x) {
                    const Vec3d p = start + step * double(x);
                    if (!grid.inside(p.x, p.y, p.z))
                        continue;
                    image.values[offset + std::size_t(x)] = grid.template sample<I>(p.x, p.y, p.z);
                    image.mask[offset + std::size_t(x)] = 1;
                }
            },
            options.threads);
    });
    return image;
}

}  // namespace lucent::mpr
