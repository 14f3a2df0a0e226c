#include "render/smoothed_volume.h"

#include <lucent/core/parallel.h>
#include <lucent/transfer/appearance.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <new>
#include <string>

namespace lucent::render {

namespace {

// Normalised Gaussian taps w[0..2r] over -r..r, r = ceil(3 sigma); one tap for a sigma too
// small to matter.
std::vector<float> gaussianTaps(double sigmaVoxels) {
    if (!(sigmaVoxels > 1e-3))
        return {1.0f};
    const int r = int(std::ceil(3 * sigmaVoxels));
    std::vector<double> w(std::size_t(2 * r + 1));
    double sum = 0;
    for (int k = -r; k <= r; ++k) {
        w[std::size_t(k + r)] =
            std::exp(-0.5 * double(k) * double(k) / (sigmaVoxels * sigmaVoxels));
        sum += w[std::size_t(k + r)];
    }
    std::vector<float> out;
    for (double x : w) out.push_back(float(x / sum));
    return out;
}

// One pass along an axis of stride `stride` and length n (clamped at the ends): each task
// filters the lines of one outer index, reading whole rows (x) so the inner loop is contiguous.
void filterAxis(const float* src,
                float* dst,
                const Vec3i& dims,
                int axis,
                const std::vector<float>& taps,
                int threads) {
    const std::int64_t nx = dims.x, ny = dims.y, nz = dims.z;
    const int r = int(taps.size() / 2);
    if (axis == 0) {
        parallelFor(
            ny * nz,
            [&](std::int64_t row) {
                const float* in = src + row * nx;
                float* out = dst + row * nx;
                for (std::int64_t x = 0; x < nx; ++x) {
                    float acc = 0;
                    for (int k = -r; k <= r; ++k)
                        acc += taps[std::size_t(k + r)] *
                               in[std::clamp<std::int64_t>(x + k, 0, nx - 1)];
                    out[x] = acc;
                }
            },
            threads);
        return;
    }
    // y or z: whole rows of x weighted and summed.
    const std::int64_t n = axis == 1 ? ny : nz, stride = axis == 1 ? nx : nx * ny;
    const std::int64_t outer = axis == 1 ? nz : ny, outerStride = axis == 1 ? nx * ny : nx;
    parallelFor(
        outer,
        [&](std::int64_t o) {
            for (std::int64_t i = 0; i < n; ++i) {
                float* out = dst + o * outerStride + i * stride;
                std::fill_n(out, nx, 0.0f);
                for (int k = -r; k <= r; ++k) {
                    const std::int64_t j = std::clamp<std::int64_t>(i + k, 0, n - 1);
                    const float* in = src + o * outerStride + j * stride;
                    const float w = taps[std::size_t(k + r)];
                    for (std::int64_t x = 0; x < nx; ++x) out[x] += w * in[x];
                }
            }
        },
        threads);
}

}  // namespace

Result<std::shared_ptr<const SmoothedVolume>> SmoothedVolume::build(const Volume& volume,
                                                                    double sigmaMm,
                                                                    int threads,
                                                                    std::int64_t maxBytes) {
    if (!(sigmaMm > 0 && sigmaMm <= transfer::kMaxGradientSmoothingMm)) {
        return makeError(ErrorCode::InvalidArgument,
                         "gradient smoothing must be from 0 to " +
                             std::to_string(int(transfer::kMaxGradientSmoothingMm)) + " mm");
    }
    const Vec3i dims = volume.dims();
    const Vec3d sp = volume.spacingMm();
    const std::int64_t voxels = std::int64_t(dims.x) * dims.y * dims.z;
    if (voxels * std::int64_t(sizeof(float)) > maxBytes) {
        char msg[200];
        std::snprintf(msg, sizeof msg,
                      "gradient smoothing needs a %.1f MiB float copy of the volume; the limit is "
                      "%.1f MiB",
                      double(voxels * 4) / (1 << 20), double(maxBytes) / (1 << 20));
        return makeError(ErrorCode::TooLarge, msg);
    }
    auto out = std::make_shared<SmoothedVolume>();
    out->source_ = volume.bytes().data();
    out->dims_ = dims;
    out->sigmaMm_ = sigmaMm;
    std::vector<float> tmp;
    try {
        out->data_.resize(std::size_t(voxels));
        tmp.resize(std::size_t(voxels));
    } catch (const std::bad_alloc&) {
        return makeError(ErrorCode::TooLarge,
                         "not enough memory for the gradient smoothing's copy of the volume");
    }
    visitVoxels(volume, [&](auto span) {
        parallelFor(
            dims.z,
            [&](std::int64_t z) {
                const std::int64_t n = std::int64_t(dims.x) * dims.y, at = z * n;
                for (std::int64_t i = 0; i < n; ++i)
                    tmp[std::size_t(at + i)] = float(span[std::size_t(at + i)]);
            },
            threads);
    });
    // Fine grids get a narrower Gaussian than asked rather than a kernel of hundreds of taps.
    const auto sigmaVoxels = [&](double spacing) {
        return std::min(sigmaMm / spacing, kMaxSigmaVoxels);
    };
    // x: tmp -> data, y: data -> tmp, z: tmp -> data.
    filterAxis(tmp.data(), out->data_.data(), dims, 0, gaussianTaps(sigmaVoxels(sp.x)), threads);
    filterAxis(out->data_.data(), tmp.data(), dims, 1, gaussianTaps(sigmaVoxels(sp.y)), threads);
    filterAxis(tmp.data(), out->data_.data(), dims, 2, gaussianTaps(sigmaVoxels(sp.z)), threads);
    return std::shared_ptr<const SmoothedVolume>(std::move(out));
}

}  // namespace lucent::render
