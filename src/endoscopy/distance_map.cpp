#include <lucent/core/parallel.h>
#include <lucent/endoscopy/distance_map.h>

#include <cmath>
#include <limits>

namespace lucent::endoscopy {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// One line of squared distances f (n samples, `step` mm apart) replaced by
// min_q (step * (p - q))^2 + f(q): the lower envelope of the parabolas rooted at each q.
void transformLine(std::vector<double>& f,
                   double step,
                   std::vector<double>& out,
                   std::vector<int>& roots,
                   std::vector<double>& bounds) {
    const int n = static_cast<int>(f.size());
    roots.assign(std::size_t(n), 0);
    bounds.assign(std::size_t(n) + 1, 0);
    int k = -1;
    const double w = step * step;
    for (int q = 0; q < n; ++q) {
        if (!std::isfinite(f[std::size_t(q)]))
            continue;
        while (k >= 0) {
            const int r = roots[std::size_t(k)];
            // Where parabola q overtakes parabola r.
            const double s = ((f[std::size_t(q)] + w * q * q) - (f[std::size_t(r)] + w * r * r)) /
                             (2 * w * (q - r));
            if (s > bounds[std::size_t(k)]) {
                ++k;
                roots[std::size_t(k)] = q;
                bounds[std::size_t(k)] = s;
                bounds[std::size_t(k) + 1] = kInfinity;
                break;
            }
            --k;
        }
        if (k < 0) {
            k = 0;
            roots[0] = q;
            bounds[0] = -kInfinity;
            bounds[1] = kInfinity;
        }
    }
    out.assign(std::size_t(n), kInfinity);
    if (k < 0)
        return;
    int j = 0;
    for (int p = 0; p < n; ++p) {
        while (bounds[std::size_t(j) + 1] < p) ++j;
        const int r = roots[std::size_t(j)];
        out[std::size_t(p)] = w * (p - r) * (p - r) + f[std::size_t(r)];
    }
}

// Applies transformLine along `axis` to every line of `squared`.
void transformAxis(
    std::vector<double>& squared, const Vec3i& d, int axis, double step, int threads) {
    const std::int64_t n = d[axis];
    const std::int64_t stride = axis == 0 ? 1 : (axis == 1 ? d.x : d.x * d.y);
    const int a = axis == 0 ? 1 : 0;  // the two other axes index the lines
    const int b = axis == 2 ? 1 : 2;
    parallelFor(
        d[b],
        [&](std::int64_t lb) {
            std::vector<double> line(static_cast<std::size_t>(n)), out, bounds;
            std::vector<int> roots;
            for (std::int64_t la = 0; la < d[a]; ++la) {
                Vec3i start{0, 0, 0};
                start[a] = la;
                start[b] = lb;
                const std::int64_t base = start.x + d.x * (start.y + d.y * start.z);
                for (std::int64_t t = 0; t < n; ++t)
                    line[std::size_t(t)] = squared[std::size_t(base + t * stride)];
                transformLine(line, step, out, roots, bounds);
                for (std::int64_t t = 0; t < n; ++t)
                    squared[std::size_t(base + t * stride)] = out[std::size_t(t)];
            }
        },
        threads);
}

}  // namespace

std::vector<float> distanceToOutsideMm(std::span<const std::uint8_t> inside,
                                       const Vec3i& dims,
                                       const Vec3d& spacingMm,
                                       int threads) {
    // Squared distance to the outside: 0 on outside voxels, unknown (infinite) inside.
    std::vector<double> squared(inside.size());
    for (std::size_t n = 0; n < inside.size(); ++n) squared[n] = inside[n] ? kInfinity : 0;
    for (int axis = 0; axis < 3; ++axis)
        transformAxis(squared, dims, axis, spacingMm[axis], threads);
    std::vector<float> distance(inside.size());
    for (std::size_t n = 0; n < inside.size(); ++n) {
        distance[n] = static_cast<float>(std::sqrt(squared[n]));
    }
    return distance;
}

}  // namespace lucent::endoscopy
