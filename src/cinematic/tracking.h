// Free-flight sampling (delta tracking) and transmittance (ratio tracking) through a medium
// whose majorant is constant over each brick: the ray crosses the brick grid with a DDA and
// draws its tentative collisions against the current brick's majorant, so empty bricks cost one
// step and thin ones few. Both are unbiased for any majorant that bounds the extinction.
#pragma once

#include <cmath>
#include <limits>

#include "medium.h"
#include "random.h"

namespace lucent::cinematic {

// A ray in index space parametrised by world distance s (mm): origin + s * direction.
struct IndexRay {
    Vec3d origin;
    Vec3d direction;
    Vec3d at(double s) const { return origin + direction * s; }
};

// The bricks a ray segment [sa, sb] crosses, in order. The first and last brick of each axis
// extend to the volume's half-voxel border (the sampler clamps there).
class BrickDda {
public:
    BrickDda(
        const Vec3i& brickSize, const Vec3i& brickDims, const IndexRay& ray, double sa, double sb)
        : s_(sa), end_(sb), brickDims_(brickDims) {
        const Vec3d p = ray.at(sa);
        for (int a = 0; a < 3; ++a) {
            const double size = double(brickSize[a]), d = ray.direction[a];
            cell_[a] = std::clamp<std::int64_t>(std::int64_t(std::floor(p[a] / size)), 0,
                                                brickDims[a] - 1);
            step_[a] = d > 0 ? 1 : -1;
            delta_[a] = d != 0 ? size / std::abs(d) : kInf;
            const double boundary = double(cell_[a] + (d > 0 ? 1 : 0)) * size;
            next_[a] = d != 0 && !atLastCell(a) ? sa + (boundary - p[a]) / d : kInf;
        }
    }

    // The next brick and the part of the segment inside it; false after the last.
    bool next(double& s0, double& s1, Vec3i& cell) {
        if (!(s_ < end_))
            return false;
        const int a =
            next_[0] < next_[1] ? (next_[0] < next_[2] ? 0 : 2) : (next_[1] < next_[2] ? 1 : 2);
        s0 = s_;
        s1 = std::min(next_[a], end_);
        cell = cell_;
        s_ = s1;
        cell_[a] += step_[a];
        next_[a] = atLastCell(a) ? kInf : next_[a] + delta_[a];
        return true;
    }

private:
    static constexpr double kInf = std::numeric_limits<double>::infinity();
    bool atLastCell(int a) const {
        return step_[a] > 0 ? cell_[a] >= brickDims_[a] - 1 : cell_[a] <= 0;
    }

    double s_, end_;
    Vec3i brickDims_;
    Vec3i cell_, step_;
    Vec3d delta_, next_;
};

// An exponential free path in optical depth (mean 1).
inline double opticalDepthSample(PathRandom& rng) {
    return -std::log1p(-rng.uniform());
}

// Delta tracking: the first real collision in [sa, sb], at sHit with the value there; false
// when the ray leaves the segment.
template <class T>
bool deltaTrack(const Medium<T>& medium,
                const IndexRay& ray,
                double sa,
                double sb,
                PathRandom& rng,
                double& sHit,
                float& value,
                std::int64_t& collisions) {
    BrickDda dda(medium.brickSize(), medium.brickDims(), ray, sa, sb);
    double s0 = 0, s1 = 0;
    Vec3i cell;
    double tau = opticalDepthSample(rng);
    while (dda.next(s0, s1, cell)) {
        const double m = medium.majorant(cell);
        if (!(m > 0))
            continue;
        double s = s0;
        while (true) {
            const double free = tau / m;
            if (s + free >= s1) {
                tau -= (s1 - s) * m;
                break;
            }
            s += free;
            ++collisions;
            const float sigma = medium.sigma(ray.at(s), value);
            if (rng.uniform() * m < double(sigma)) {
                sHit = s;
                return true;
            }
            tau = opticalDepthSample(rng);
        }
    }
    return false;
}

// Residual ratio tracking: an unbiased estimate of the transmittance over [sa, sb]. In each
// brick the minorant's share is taken analytically (exp(-minorant * length)) and only the
// residual extinction is sampled against majorant - minorant, so homogeneous bricks (solid
// bone, air) cost no samples. Russian roulette once the estimate falls below 0.1 keeps long
// shadow rays through thin tissue cheap.
template <class T>
double ratioTrack(const Medium<T>& medium,
                  const IndexRay& ray,
                  double sa,
                  double sb,
                  PathRandom& rng,
                  std::int64_t& collisions) {
    BrickDda dda(medium.brickSize(), medium.brickDims(), ray, sa, sb);
    double s0 = 0, s1 = 0;
    Vec3i cell;
    double transmittance = 1;
    auto roulette = [&] {
        if (transmittance >= 0.1)
            return true;
        if (rng.uniform() < 0.5)
            return false;
        transmittance *= 2;
        return true;
    };
    while (dda.next(s0, s1, cell)) {
        const double m = medium.majorant(cell);
        if (!(m > 0))
            continue;
        const double control = medium.minorant(cell), residual = m - control;
        transmittance *= std::exp(-control * (s1 - s0));
        if (!roulette())
            return 0;
        if (!(residual > 0))
            continue;
        for (double s = s0 + opticalDepthSample(rng) / residual; s < s1;
             s += opticalDepthSample(rng) / residual) {
            ++collisions;
            float value = 0;
            const double sigma = double(medium.sigma(ray.at(s), value));
            transmittance *= std::max(0.0, 1.0 - (sigma - control) / residual);
            if (!roulette())
                return 0;
        }
    }
    return transmittance;
}

}  // namespace lucent::cinematic
