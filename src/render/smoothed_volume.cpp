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

// One line of n values (stride apart in `in`) filtered into out[0..n), clamped at the ends.
void filterLine(const float* in, std::int64_t n, const std::vector<float>& taps, float* out) {
    const int r = int(taps.size() / 2);
    for (std::int64_t x = 0; x < n; ++x) {
        float acc = 0;
        for (int k = -r; k <= r; ++k)
            acc += taps[std::size_t(k + r)] * in[std::clamp<std::int64_t>(x + k, 0, n - 1)];
        out[x] = acc;
    }
}

// Rows of nx values, `count` of them, filtered across rows (row i from rows i-r..i+r) into
// out, rows `stride` floats apart: the inner loop runs along contiguous x.
void filterRows(const float* in,
                std::int64_t count,
                std::int64_t nx,
                std::int64_t stride,
                const std::vector<float>& taps,
                float* out) {
    const int r = int(taps.size() / 2);
    for (std::int64_t i = 0; i < count; ++i) {
        float* o = out + i * stride;
        std::fill_n(o, nx, 0.0f);
        for (int k = -r; k <= r; ++k) {
            const float* row = in + std::clamp<std::int64_t>(i + k, 0, count - 1) * nx;
            const float w = taps[std::size_t(k + r)];
            for (std::int64_t x = 0; x < nx; ++x) o[x] += w * row[x];
        }
    }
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
    try {
        out->data_.resize(std::size_t(voxels));
    } catch (const std::bad_alloc&) {
        return makeError(ErrorCode::TooLarge,
                         "not enough memory for the gradient smoothing's copy of the volume");
    }
    // Fine grids get a narrower Gaussian than asked rather than a kernel of hundreds of taps.
    const auto taps = [&](double spacing) {
        return gaussianTaps(std::min(sigmaMm / spacing, kMaxSigmaVoxels));
    };
    const auto tx = taps(sp.x), ty = taps(sp.y), tz = taps(sp.z);
    const std::int64_t nx = dims.x, ny = dims.y, nz = dims.z;
    float* data = out->data_.data();
    // In place, one pass per axis, each task with its own copy of what it reads (a row, a
    // z-slice, a y-plane), so the copy is the only volume-sized buffer.
    visitVoxels(volume, [&](auto span) {
        parallelFor(
            ny * nz,
            [&](std::int64_t row) {
                std::vector<float> line(static_cast<std::size_t>(nx));
                for (std::int64_t x = 0; x < nx; ++x)
                    line[std::size_t(x)] = float(span[std::size_t(row * nx + x)]);
                filterLine(line.data(), nx, tx, data + row * nx);
            },
            threads);
    });
    parallelFor(
        nz,
        [&](std::int64_t z) {
            float* slice = data + z * nx * ny;
            const std::vector<float> copy(slice, slice + nx * ny);
            filterRows(copy.data(), ny, nx, nx, ty, slice);
        },
        threads);
    parallelFor(
        ny,
        [&](std::int64_t y) {
            std::vector<float> plane(std::size_t(nx * nz));
            for (std::int64_t z = 0; z < nz; ++z)
                std::copy_n(data + (z * ny + y) * nx, nx, plane.data() + z * nx);
            filterRows(plane.data(), nz, nx, nx * ny, tz, data + y * nx);
        },
        threads);
    return std::shared_ptr<const SmoothedVolume>(std::move(out));
}

}  // namespace lucent::render
