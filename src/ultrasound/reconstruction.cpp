#include <lucent/ultrasound/reconstruction.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

#include "ultrasound/hole_filling.h"

namespace lucent::ultrasound {

namespace {

Error invalid(const std::string& message) {
    return makeError(ErrorCode::InvalidArgument, message);
}

// The clip rectangle of `settings` on frames of this size (the whole frame by default).
Result<ClipRectangle> clipFor(const Vec3i& frameDims, const ReconstructionSettings& settings) {
    ClipRectangle clip{0, 0, int(frameDims.x), int(frameDims.y)};
    if (!settings.clip)
        return clip;
    clip = *settings.clip;
    if (clip.x < 0 || clip.y < 0 || clip.width <= 0 || clip.height <= 0 || clip.x >= frameDims.x ||
        clip.y >= frameDims.y)
        return invalid("the clip rectangle " + std::to_string(clip.x) + "," +
                       std::to_string(clip.y) + "," + std::to_string(clip.width) + "," +
                       std::to_string(clip.height) + " is not inside the " +
                       std::to_string(frameDims.x) + "x" + std::to_string(frameDims.y) + " frames");
    clip.width = std::min(clip.width, int(frameDims.x) - clip.x);
    clip.height = std::min(clip.height, int(frameDims.y) - clip.y);
    return clip;
}

Result<void> checkSettings(const ReconstructionSettings& s) {
    for (int a = 0; a < 3; ++a) {
        if (!(s.spacingMm[a] >= 1e-3 && s.spacingMm[a] <= 1e3))
            return invalid("the output spacing must be 0.001 to 1000 mm");
    }
    if (s.fan) {
        const FanMask& f = *s.fan;
        for (double a : f.anglesDeg) {
            if (!(std::abs(a) <= 180))
                return invalid("fan angles must be within -180..180 degrees");
        }
        if (!std::isfinite(f.originPixel[0]) || !std::isfinite(f.originPixel[1]) ||
            !(f.radiusStartPixel >= 0) || !(f.radiusStopPixel > f.radiusStartPixel))
            return invalid(
                "the fan needs a finite origin and 0 <= radius start < radius stop (pixels)");
    }
    if (s.pixelRejectionThreshold && std::isnan(*s.pixelRejectionThreshold))
        return invalid("the pixel rejection threshold is not a number");
    for (const HoleFillingElement& e : s.holeFilling) LUCENT_TRY(checkHoleFillingElement(e));
    return {};
}

// Which pixels of a frame are pasted: the clip rectangle, and the fan where there is one.
std::vector<std::uint8_t> pixelMask(const Vec3i& frameDims,
                                    const ClipRectangle& clip,
                                    const std::optional<FanMask>& fan) {
    std::vector<std::uint8_t> keep(std::size_t(frameDims.x) * std::size_t(frameDims.y), 0);
    const double lo = fan ? std::min(fan->anglesDeg[0], fan->anglesDeg[1]) : 0;
    const double hi = fan ? std::max(fan->anglesDeg[0], fan->anglesDeg[1]) : 0;
    for (int y = clip.y; y < clip.y + clip.height; ++y) {
        for (int x = clip.x; x < clip.x + clip.width; ++x) {
            bool inside = true;
            if (fan) {
                const double dx = x - fan->originPixel[0], dy = y - fan->originPixel[1];
                const double r = std::hypot(dx, dy);
                const double angle = std::atan2(dx, dy) * 180 / 3.14159265358979323846;
                inside = r >= fan->radiusStartPixel && r <= fan->radiusStopPixel && angle >= lo &&
                         angle <= hi;
            }
            keep[std::size_t(y) * std::size_t(frameDims.x) + std::size_t(x)] = inside;
        }
    }
    return keep;
}

// The accumulation buffers of one reconstruction: sum (or maximum, or latest value) and
// weight per voxel, and for LATEST the frame that wrote last.
struct Accumulator {
    Vec3i dims;
    Compounding compounding = Compounding::Mean;
    std::vector<float> value, weight;
    std::vector<std::int32_t> lastFrame;

    void add(std::int64_t at, float v, float w, std::int32_t order) {
        const auto i = std::size_t(at);
        switch (compounding) {
            case Compounding::Mean:
                value[i] += w * v;
                weight[i] += w;
                return;
            case Compounding::Maximum:
                value[i] = weight[i] > 0 ? std::max(value[i], v) : v;
                weight[i] = 1;
                return;
            case Compounding::Latest:
                if (lastFrame[i] != order) {
                    lastFrame[i] = order;
                    value[i] = 0;
                    weight[i] = 0;
                }
                value[i] += w * v;
                weight[i] += w;
                return;
        }
    }
    float result(std::int64_t at) const {
        const auto i = std::size_t(at);
        return compounding == Compounding::Maximum ? value[i] : value[i] / weight[i];
    }
};

// Pastes the pixels of one frame whose voxels lie in slices [k0, k1) of the output.
class SlabPaster {
public:
    SlabPaster(Accumulator& acc, Interpolation interpolation, std::int64_t k0, std::int64_t k1)
        : acc_(acc), linear_(interpolation == Interpolation::Linear), k0_(k0), k1_(k1) {}

    template <class T>
    void pasteFrame(const T* pixels,
                    const Vec3i& frameDims,
                    const ClipRectangle& clip,
                    const std::vector<std::uint8_t>& keep,
                    const Affine3& indexFromPixel,
                    std::optional<double> threshold,
                    std::int32_t order) {
        const Vec3d step = indexFromPixel.linear.col(0);
        for (int y = clip.y; y < clip.y + clip.height; ++y) {
            const Vec3d rowStart =
                indexFromPixel.translation + indexFromPixel.linear.col(1) * double(y);
            int x0 = clip.x, x1 = clip.x + clip.width - 1;
            if (!columnsInSlab(rowStart.z, step.z, x0, x1))
                continue;
            const std::size_t row = std::size_t(y) * std::size_t(frameDims.x);
            for (int x = x0; x <= x1; ++x) {
                if (!keep[row + std::size_t(x)])
                    continue;
                const double v = double(pixels[row + std::size_t(x)]);
                if (threshold && v < *threshold)
                    continue;
                const Vec3d p = rowStart + step * double(x);
                if (linear_) {
                    pasteLinear(p, float(v), order);
                } else {
                    pasteNearest(p, float(v), order);
                }
            }
        }
    }

private:
    // Narrows [x0, x1] to the columns whose z index can touch the slab; false if none.
    bool columnsInSlab(double z0, double dz, int& x0, int& x1) const {
        const double lo = double(k0_) - 1, hi = double(k1_);
        if (std::abs(dz) < 1e-12)
            return z0 >= lo && z0 <= hi;
        double a = (lo - z0) / dz, b = (hi - z0) / dz;
        if (a > b)
            std::swap(a, b);
        x0 = std::max(x0, int(std::max(-1e9, std::floor(a))));
        x1 = std::min(x1, int(std::min(1e9, std::ceil(b))));
        return x0 <= x1;
    }

    void pasteNearest(const Vec3d& p, float v, std::int32_t order) {
        // Round half up, as PLUS does.
        const double fx = std::floor(p.x + 0.5), fy = std::floor(p.y + 0.5),
                     fz = std::floor(p.z + 0.5);
        if (!(fx >= 0 && fy >= 0 && fz >= double(k0_) && fx < double(acc_.dims.x) &&
              fy < double(acc_.dims.y) && fz < double(k1_)))
            return;
        acc_.add(index(std::int64_t(fx), std::int64_t(fy), std::int64_t(fz)), v, 1, order);
    }

    // Into the 8 voxels around p, by trilinear weight; only where all 8 are inside the volume.
    // MAXIMUM takes the voxels of weight >= 1/8, the nearest ones, as PLUS does.
    void pasteLinear(const Vec3d& p, float v, std::int32_t order) {
        const double fx = std::floor(p.x), fy = std::floor(p.y), fz = std::floor(p.z);
        if (!(fx >= 0 && fy >= 0 && fz >= 0 && fx + 1 < double(acc_.dims.x) &&
              fy + 1 < double(acc_.dims.y) && fz + 1 < double(acc_.dims.z)))
            return;
        const double tx = p.x - fx, ty = p.y - fy, tz = p.z - fz;
        const auto ix = std::int64_t(fx), iy = std::int64_t(fy), iz = std::int64_t(fz);
        for (int c = 0; c < 8; ++c) {
            const int dx = c & 1, dy = (c >> 1) & 1, dz = c >> 2;
            const std::int64_t k = iz + dz;
            if (k < k0_ || k >= k1_)
                continue;
            const double w = (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty) * (dz ? tz : 1 - tz);
            if (acc_.compounding == Compounding::Maximum ? w < 0.125 : w <= 0)
                continue;
            acc_.add(index(ix + dx, iy + dy, k), v, float(w), order);
        }
    }

    std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
        return i + std::int64_t(acc_.dims.x) * (j + std::int64_t(acc_.dims.y) * k);
    }

    Accumulator& acc_;
    const bool linear_;
    const std::int64_t k0_, k1_;
};

}  // namespace

const char* toString(Interpolation interpolation) {
    return interpolation == Interpolation::Linear ? "LINEAR" : "NEAREST_NEIGHBOR";
}

const char* toString(Compounding compounding) {
    switch (compounding) {
        case Compounding::Mean:
            return "MEAN";
        case Compounding::Maximum:
            return "MAXIMUM";
        case Compounding::Latest:
            return "LATEST";
    }
    return "MEAN";
}

Result<VolumeGeometry> outputGeometry(const Volume& images,
                                      const std::vector<PlacedFrame>& frames,
                                      const ReconstructionSettings& settings) {
    LUCENT_TRY(checkSettings(settings));
    VolumeGeometry g;
    g.spacingMm = settings.spacingMm;
    if (settings.originMm && settings.dims) {
        g.originMm = *settings.originMm;
        g.dims = *settings.dims;
        LUCENT_TRY(g.validate());
        return g;
    }
    if (frames.empty())
        return invalid("no frame is tracked: nothing to reconstruct");
    LUCENT_ASSIGN_OR_RETURN(ClipRectangle clip, clipFor(images.dims(), settings));
    // The far corner is clip origin + size, capped at the last pixel: PLUS's extent rule,
    // which the baselines' grids follow (it counts one pixel more than the rectangle holds).
    const double x0 = clip.x, y0 = clip.y;
    const double x1 = double(std::min(images.dims().x - 1, std::int64_t(clip.x + clip.width)));
    const double y1 = double(std::min(images.dims().y - 1, std::int64_t(clip.y + clip.height)));
    Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const PlacedFrame& f : frames) {
        for (const Vec3d corner :
             {Vec3d{x0, y0, 0}, Vec3d{x1, y0, 0}, Vec3d{x0, y1, 0}, Vec3d{x1, y1, 0}}) {
            const Vec3d p = f.imageToReference.apply(corner);
            for (int a = 0; a < 3; ++a) {
                lo[a] = std::min(lo[a], p[a]);
                hi[a] = std::max(hi[a], p[a]);
            }
        }
    }
    g.originMm = settings.originMm.value_or(lo);
    for (int a = 0; a < 3; ++a) {
        const double n = std::round((hi[a] - g.originMm[a]) / g.spacingMm[a]) + 1;
        if (!(n >= 1 && n <= 1e6))
            return invalid(std::string("the output grid from its origin to the frames' far side "
                                       "is not 1 to 1000000 voxels along ") +
                           "xyz"[a] + "; check the origin and the spacing");
        g.dims[a] = std::int64_t(n);
    }
    if (settings.dims)
        g.dims = *settings.dims;
    LUCENT_TRY(g.validate());
    return g;
}

Result<Reconstruction> reconstructVolume(const Volume& images,
                                         const std::vector<PlacedFrame>& frames,
                                         const ReconstructionSettings& settings,
                                         const ReconstructionOptions& options) {
    LUCENT_ASSIGN_OR_RETURN(VolumeGeometry geometry, outputGeometry(images, frames, settings));
    LUCENT_ASSIGN_OR_RETURN(ClipRectangle clip, clipFor(images.dims(), settings));
    const std::int64_t n = geometry.voxelCount();
    // Per voxel: value and weight sums (8 bytes), the frame that wrote last (LATEST, 4), the
    // compounded values and their known mask (5), and hole filling's copy of both (5).
    const std::uint64_t working =
        std::uint64_t(n) *
        (13 + (settings.compounding == Compounding::Latest ? 4 : 0) + (settings.fillHoles ? 5 : 0));
    if (working > options.maxBytes)
        return makeError(ErrorCode::TooLarge,
                         "the " + std::to_string(geometry.dims.x) + "x" +
                             std::to_string(geometry.dims.y) + "x" +
                             std::to_string(geometry.dims.z) +
                             " output grid needs more than the memory limit; raise "
                             "--max-memory or the output spacing");
    LUCENT_TRY(checkVolumeSize(geometry.dims, images.type(), options.maxBytes - working));
    for (const PlacedFrame& f : frames) {
        if (f.index < 0 || f.index >= images.dims().z)
            return invalid("frame " + std::to_string(f.index) + " is not in the images");
    }

    Accumulator acc{geometry.dims,
                    settings.compounding,
                    std::vector<float>(std::size_t(n), 0),
                    std::vector<float>(std::size_t(n), 0),
                    {}};
    if (settings.compounding == Compounding::Latest)
        acc.lastFrame.assign(std::size_t(n), -1);
    const std::vector<std::uint8_t> keep = pixelMask(images.dims(), clip, settings.fan);
    const Affine3 indexFromReference = geometry.indexFromWorld();
    std::vector<Affine3> indexFromPixel;
    for (const PlacedFrame& f : frames)
        indexFromPixel.push_back(indexFromReference * f.imageToReference);

    // Slabs of output slices, each pasted by one thread from every frame in order: every
    // voxel sees its contributions in the same order for any thread count.
    const std::int64_t slab =
        std::max<std::int64_t>(1, geometry.dims.z / (8 * std::int64_t(defaultThreadCount())));
    const std::int64_t slabs = (geometry.dims.z + slab - 1) / slab;
    std::atomic<bool> cancelled{false};
    std::atomic<std::int64_t> done{0};
    std::mutex progressMutex;
    const std::int64_t frameVoxels = std::int64_t(images.dims().x) * images.dims().y;
    parallelFor(
        slabs,
        [&](std::int64_t s) {
            if (cancelled)
                return;
            SlabPaster paster(acc, settings.interpolation, s * slab,
                              std::min<std::int64_t>(geometry.dims.z, (s + 1) * slab));
            visitVoxels(images, [&](auto pixels) {
                for (std::size_t f = 0; f < frames.size(); ++f)
                    paster.pasteFrame(pixels.data() + frames[f].index * frameVoxels, images.dims(),
                                      clip, keep, indexFromPixel[f],
                                      settings.pixelRejectionThreshold, std::int32_t(f));
            });
            const double fraction = double(++done) / double(slabs + (settings.fillHoles ? 1 : 0));
            if (options.progress) {
                std::lock_guard lock(progressMutex);
                if (!cancelled && !options.progress(fraction))
                    cancelled = true;
            }
        },
        options.threads);
    if (cancelled)
        return makeError(ErrorCode::Cancelled, "reconstruction cancelled");

    Reconstruction out;
    std::vector<float> values(std::size_t(n), 0);
    std::vector<std::uint8_t> known(std::size_t(n), 0);
    for (std::int64_t i = 0; i < n; ++i) {
        if (acc.weight[std::size_t(i)] > 0) {
            values[std::size_t(i)] = acc.result(i);
            known[std::size_t(i)] = 1;
            ++out.filledVoxels;
        }
    }
    if (settings.fillHoles && !settings.holeFilling.empty())
        out.holeFilledVoxels = fillHoles(geometry.dims, values, known, acc.weight,
                                         settings.holeFilling, options.threads);

    LUCENT_ASSIGN_OR_RETURN(out.volume, Volume::create(geometry, images.type(), options.maxBytes));
    visitVoxels(out.volume, [&](auto voxels) {
        using T = std::remove_cv_t<typename decltype(voxels)::element_type>;
        for (std::int64_t i = 0; i < n; ++i) {
            if (known[std::size_t(i)])
                voxels[std::size_t(i)] = roundToVoxel<T>(double(values[std::size_t(i)]));
        }
    });
    out.volume.info().modality = "US";
    out.volume.info().notes.push_back(
        std::string("reconstructed from ") + std::to_string(frames.size()) + " tracked frames (" +
        toString(settings.interpolation) + ", " + toString(settings.compounding) +
        (settings.fillHoles ? ", holes filled" : "") + ")");
    if (options.progress)
        options.progress(1.0);
    return out;
}

}  // namespace lucent::ultrasound
