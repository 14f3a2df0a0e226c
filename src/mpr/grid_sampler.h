// Internal: sampling a typed voxel grid at continuous index positions for reslicing, with an
// inside test against the voxel box and nearest / trilinear / Catmull-Rom interpolation.
#pragma once

#include <lucent/core/math.h>
#include <lucent/mpr/reslice.h>
#include <lucent/volume/volume.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace lucent::mpr::detail {

// Positions within this many voxels of a voxel centre are snapped to it, so reslicing at voxel
// centres reproduces voxel values exactly despite rounding in the world -> index transform.
inline constexpr double kSnapVoxels = 1e-6;

template <class T>
struct Grid {
    using value_type = T;
    const T* data = nullptr;
    std::int64_t n[3] = {0, 0, 0};
    std::int64_t stride[3] = {1, 0, 0};
    double lo = -0.5 - kSnapVoxels;
    double hi[3] = {0, 0, 0};             // n - 0.5 + snap
    double maxCoord[3] = {0, 0, 0};       // n - 1
    std::int64_t maxBase[3] = {0, 0, 0};  // max(n - 2, 0)
    std::int64_t next[3] = {0, 0, 0};     // stride to the +1 neighbour, 0 on a 1-voxel axis

    Grid(const T* d, const Vec3i& dims) : data(d) {
        n[0] = dims.x;
        n[1] = dims.y;
        n[2] = dims.z;
        stride[0] = 1;
        stride[1] = dims.x;
        stride[2] = dims.x * dims.y;
        for (int a = 0; a < 3; ++a) {
            hi[a] = double(n[a]) - 0.5 + kSnapVoxels;
            maxCoord[a] = double(n[a] - 1);
            maxBase[a] = std::max<std::int64_t>(n[a] - 2, 0);
            next[a] = n[a] > 1 ? stride[a] : 0;
        }
    }

    bool inside(double x, double y, double z) const {
        return x >= lo && y >= lo && z >= lo && x <= hi[0] && y <= hi[1] && z <= hi[2];
    }

    // Clamped nearest index along axis a.
    std::int64_t nearestIndex(double x, int a) const {
        const double c = std::clamp(x, 0.0, double(n[a] - 1));
        return std::int64_t(c + 0.5);
    }

    float nearest(double x, double y, double z) const {
        return float(data[nearestIndex(x, 0) + stride[1] * nearestIndex(y, 1) +
                          stride[2] * nearestIndex(z, 2)]);
    }

    // Base offset and fraction for linear interpolation along axis a. The base stays at most
    // n-2 so its neighbour (offset next[a]) exists; the fraction is snapped to 0 or 1 near the
    // ends, and (1-f) a + f b is exact at both. Branch-free (selects) for the inner loop.
    void linearAxis(double x, int a, std::int64_t& offset, float& frac) const {
        const double c = std::min(std::max(x, 0.0), maxCoord[a]);
        const std::int64_t i = std::min(std::int64_t(c), maxBase[a]);
        double f = c - double(i);
        f = f < kSnapVoxels ? 0.0 : f;
        f = f > 1 - kSnapVoxels ? 1.0 : f;
        offset = i * stride[a];
        frac = float(f);
    }

    float linear(double x, double y, double z) const {
        std::int64_t bx, by, bz;
        float fx, fy, fz;
        linearAxis(x, 0, bx, fx);
        linearAxis(y, 1, by, fy);
        linearAxis(z, 2, bz, fz);
        const std::int64_t dx = next[0], dy = next[1], dz = next[2];
        const T* p = data + bx + by + bz;
        auto lerp = [](float a, float b, float f) { return (1 - f) * a + f * b; };
        const float c00 = lerp(float(p[0]), float(p[dx]), fx);
        const float c10 = lerp(float(p[dy]), float(p[dy + dx]), fx);
        const float c01 = lerp(float(p[dz]), float(p[dz + dx]), fx);
        const float c11 = lerp(float(p[dz + dy]), float(p[dz + dy + dx]), fx);
        return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
    }

    // Catmull-Rom weights and clamped tap offsets along axis a.
    void cubicAxis(double x, int a, std::int64_t off[4], float w[4]) const {
        const double c = std::clamp(x, 0.0, double(n[a] - 1));
        std::int64_t i = std::int64_t(std::floor(c));
        double t = c - double(i);
        if (t < kSnapVoxels) {
            t = 0;
        } else if (t > 1 - kSnapVoxels) {
            t = 0;
            ++i;
        }
        const double t2 = t * t, t3 = t2 * t;
        w[0] = float(0.5 * (-t3 + 2 * t2 - t));
        w[1] = float(0.5 * (3 * t3 - 5 * t2 + 2));
        w[2] = float(0.5 * (-3 * t3 + 4 * t2 + t));
        w[3] = float(0.5 * (t3 - t2));
        for (int k = 0; k < 4; ++k) {
            const std::int64_t idx = std::clamp<std::int64_t>(i - 1 + k, 0, n[a] - 1);
            off[k] = idx * stride[a];
        }
    }

    float cubic(double x, double y, double z) const {
        std::int64_t ox[4], oy[4], oz[4];
        float wx[4], wy[4], wz[4];
        cubicAxis(x, 0, ox, wx);
        cubicAxis(y, 1, oy, wy);
        cubicAxis(z, 2, oz, wz);
        float sum = 0;
        for (int c = 0; c < 4; ++c) {
            if (wz[c] == 0)
                continue;
            float sz = 0;
            for (int b = 0; b < 4; ++b) {
                if (wy[b] == 0)
                    continue;
                const T* row = data + oz[c] + oy[b];
                const float sx = wx[0] * float(row[ox[0]]) + wx[1] * float(row[ox[1]]) +
                                 wx[2] * float(row[ox[2]]) + wx[3] * float(row[ox[3]]);
                sz += wy[b] * sx;
            }
            sum += wz[c] * sz;
        }
        return sum;
    }

    template <SliceInterpolation I>
    float sample(double x, double y, double z) const {
        if constexpr (I == SliceInterpolation::Nearest) {
            return nearest(x, y, z);
        } else if constexpr (I == SliceInterpolation::Linear) {
            return linear(x, y, z);
        } else {
            return cubic(x, y, z);
        }
    }
};

// Calls f.template operator()<T, I>(grid) with the grid typed to the volume's voxels.
template <class F>
decltype(auto) withGrid(const Volume& volume, SliceInterpolation interpolation, F&& f) {
    return visitVoxels(volume, [&](auto voxels) -> decltype(auto) {
        using T = typename decltype(voxels)::value_type;
        const Grid<std::remove_const_t<T>> grid(voxels.data(), volume.dims());
        switch (interpolation) {
            case SliceInterpolation::Nearest:
                return f.template operator()<SliceInterpolation::Nearest>(grid);
            case SliceInterpolation::Cubic:
                return f.template operator()<SliceInterpolation::Cubic>(grid);
            case SliceInterpolation::Linear:
                break;
        }
        return f.template operator()<SliceInterpolation::Linear>(grid);
    });
}

}  // namespace lucent::mpr::detail
