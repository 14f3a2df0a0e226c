#include <lucent/endoscopy/centerline.h>
#include <lucent/endoscopy/distance_map.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

namespace lucent::endoscopy {

namespace {

std::string pointText(const Vec3d& p) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.1f, %.1f, %.1f)", p.x, p.y, p.z);
    return text;
}

// The working region: the lumen flags over the whole grid.
struct Lumen {
    Vec3i dims;
    std::vector<std::uint8_t> inside;
    std::int64_t index(const Vec3i& p) const { return p.x + dims.x * (p.y + dims.y * p.z); }
    bool contains(const Vec3i& p) const {
        return p.x >= 0 && p.y >= 0 && p.z >= 0 && p.x < dims.x && p.y < dims.y && p.z < dims.z;
    }
};

Lumen thresholdLumen(const Volume& volume, double threshold) {
    Lumen lumen;
    lumen.dims = volume.dims();
    lumen.inside.resize(std::size_t(volume.voxelCount()));
    visitVoxels(volume, [&](auto voxels) {
        for (std::size_t n = 0; n < voxels.size(); ++n) {
            lumen.inside[n] = double(voxels[n]) < threshold ? 1 : 0;
        }
    });
    return lumen;
}

// The lumen voxel nearest to `pointMm` within snapMm (searching a box of voxels around it).
Result<Vec3i> snapToLumen(const Volume& volume,
                          const Lumen& lumen,
                          const Vec3d& pointMm,
                          double snapMm,
                          const char* which) {
    const Vec3d p = volume.indexFromWorld().apply(pointMm);
    const Vec3i centre{std::llround(p.x), std::llround(p.y), std::llround(p.z)};
    if (!lumen.contains(centre)) {
        return makeError(
            ErrorCode::InvalidArgument,
            std::string(which) + " point " + pointText(pointMm) + " is outside the volume");
    }
    const Vec3d s = volume.spacingMm();
    const Vec3i reach{std::int64_t(std::ceil(snapMm / s.x)), std::int64_t(std::ceil(snapMm / s.y)),
                      std::int64_t(std::ceil(snapMm / s.z))};
    double best = std::numeric_limits<double>::infinity();
    Vec3i found = centre;
    for (std::int64_t dz = -reach.z; dz <= reach.z; ++dz)
        for (std::int64_t dy = -reach.y; dy <= reach.y; ++dy)
            for (std::int64_t dx = -reach.x; dx <= reach.x; ++dx) {
                const Vec3i q = centre + Vec3i{dx, dy, dz};
                if (!lumen.contains(q) || !lumen.inside[std::size_t(lumen.index(q))])
                    continue;
                const double d = length(cwiseMul(toDouble(Vec3i{dx, dy, dz}), s));
                if (d <= snapMm && d < best) {
                    best = d;
                    found = q;
                }
            }
    if (!std::isfinite(best)) {
        return makeError(ErrorCode::InvalidArgument,
                         std::string(which) + " point " + pointText(pointMm) +
                             " is not in the lumen (no voxel below the threshold within " +
                             std::to_string(int(snapMm)) + " mm)");
    }
    return found;
}

// Dijkstra over the 26-neighbourhood of lumen voxels; returns the voxel chain from -> to.
Result<std::vector<Vec3i>> cheapestPath(const Lumen& lumen,
                                        const std::vector<float>& distance,
                                        const Vec3d& spacing,
                                        const Vec3i& from,
                                        const Vec3i& to,
                                        const ProgressFn& progress) {
    const std::size_t n = lumen.inside.size();
    float widest = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (lumen.inside[i] && std::isfinite(distance[i]))
            widest = std::max(widest, distance[i]);
    }
    // A step costs its length times (1 / widest^2 + 1 / d^2): near the wall it is dear, and in
    // the widest part length still counts, so the path does not wander.
    const double base = widest > 0 ? 1.0 / (double(widest) * widest) : 1.0;
    std::vector<float> cost(n, std::numeric_limits<float>::infinity());
    std::vector<std::uint32_t> parent(n, std::numeric_limits<std::uint32_t>::max());
    using Entry = std::pair<float, std::uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    const auto start = static_cast<std::uint32_t>(lumen.index(from));
    const auto goal = static_cast<std::uint32_t>(lumen.index(to));
    cost[start] = 0;
    open.push({0.0f, start});
    std::size_t settled = 0;
    const auto& d = lumen.dims;
    while (!open.empty()) {
        const auto [c, at] = open.top();
        open.pop();
        if (c > cost[at])
            continue;
        if (at == goal)
            break;
        if (++settled % (1u << 20) == 0 && progress &&
            !progress(0.5 + 0.5 * double(settled) / double(n))) {
            return makeError(ErrorCode::Cancelled, "centre line search cancelled");
        }
        const Vec3i p{std::int64_t(at % std::uint64_t(d.x)),
                      std::int64_t(at / std::uint64_t(d.x) % std::uint64_t(d.y)),
                      std::int64_t(at / std::uint64_t(d.x * d.y))};
        for (std::int64_t dz = -1; dz <= 1; ++dz)
            for (std::int64_t dy = -1; dy <= 1; ++dy)
                for (std::int64_t dx = -1; dx <= 1; ++dx) {
                    const Vec3i q = p + Vec3i{dx, dy, dz};
                    if ((dx | dy | dz) == 0 || !lumen.contains(q))
                        continue;
                    const auto qi = static_cast<std::uint32_t>(lumen.index(q));
                    if (!lumen.inside[qi])
                        continue;
                    const double dq = std::max(double(distance[qi]), 1e-3);
                    const double step = length(cwiseMul(toDouble(Vec3i{dx, dy, dz}), spacing));
                    const float next = c + float(step * (base + 1.0 / (dq * dq)));
                    if (next < cost[qi]) {
                        cost[qi] = next;
                        parent[qi] = at;
                        open.push({next, qi});
                    }
                }
    }
    if (!std::isfinite(cost[goal])) {
        return makeError(ErrorCode::InvalidArgument,
                         "no path through the lumen joins the two points (they are in separate "
                         "air spaces at this threshold)");
    }
    std::vector<Vec3i> chain;
    for (std::uint32_t at = goal;; at = parent[at]) {
        chain.push_back({std::int64_t(at % std::uint64_t(d.x)),
                         std::int64_t(at / std::uint64_t(d.x) % std::uint64_t(d.y)),
                         std::int64_t(at / std::uint64_t(d.x * d.y))});
        if (at == start)
            break;
    }
    std::reverse(chain.begin(), chain.end());
    return chain;
}

}  // namespace

std::vector<Vec3d> smoothPath(const std::vector<Vec3d>& points,
                              double spacingMm,
                              double smoothingMm) {
    if (points.size() < 2 || !(spacingMm > 0))
        return points;
    // Arc length of every point, then evenly spaced samples, each the mean of the polyline
    // over a window smoothingMm wide (clipped at the ends, so the end points stay).
    std::vector<double> arc(points.size(), 0);
    for (std::size_t i = 1; i < points.size(); ++i)
        arc[i] = arc[i - 1] + length(points[i] - points[i - 1]);
    const double total = arc.back();
    auto at = [&](double s) {
        s = std::clamp(s, 0.0, total);
        const auto it = std::upper_bound(arc.begin(), arc.end(), s);
        const std::size_t i =
            std::min<std::size_t>(std::size_t(it - arc.begin()), points.size() - 1);
        if (i == 0)
            return points.front();
        const double span = arc[i] - arc[i - 1];
        const double f = span > 0 ? (s - arc[i - 1]) / span : 0;
        return points[i - 1] + (points[i] - points[i - 1]) * f;
    };
    const int count = std::max(2, int(std::ceil(total / spacingMm)) + 1);
    const int taps = std::max(1, int(std::round(smoothingMm / spacingMm)));
    std::vector<Vec3d> out;
    out.reserve(std::size_t(count));
    for (int k = 0; k < count; ++k) {
        const double s = total * k / (count - 1);
        const double half = std::min({0.5 * smoothingMm, s, total - s});
        Vec3d sum{0, 0, 0};
        for (int t = -taps; t <= taps; ++t) sum += at(s + half * t / taps);
        out.push_back(sum / double(2 * taps + 1));
    }
    return out;
}

Result<std::vector<Vec3d>> findCenterline(const Volume& volume,
                                          const Vec3d& fromMm,
                                          const Vec3d& toMm,
                                          const CenterlineOptions& options) {
    if (!std::isfinite(options.threshold) || !(options.spacingMm > 0) ||
        !(options.smoothingMm >= 0) || !(options.snapMm >= 0)) {
        return makeError(ErrorCode::InvalidArgument,
                         "centre line options must be finite, spacing above 0");
    }
    const auto voxels = static_cast<std::uint64_t>(volume.voxelCount());
    if (voxels >= std::numeric_limits<std::uint32_t>::max()) {
        return makeError(ErrorCode::TooLarge,
                         "centre lines need a volume under 2^32 voxels (crop it first)");
    }
    // lumen flags 1, distance 4 (+8 while computed), cost 4, parent 4, plus the search queue.
    const std::uint64_t need = voxels * 25;
    if (options.maxBytes && need > options.maxBytes) {
        return makeError(ErrorCode::TooLarge, "the centre line search needs about " +
                                                  std::to_string(need >> 20) +
                                                  " MiB, over the memory limit");
    }
    const Lumen lumen = thresholdLumen(volume, options.threshold);
    LUCENT_ASSIGN_OR_RETURN(const Vec3i from,
                            snapToLumen(volume, lumen, fromMm, options.snapMm, "--from"));
    LUCENT_ASSIGN_OR_RETURN(const Vec3i to,
                            snapToLumen(volume, lumen, toMm, options.snapMm, "--to"));
    const auto distance =
        distanceToOutsideMm(lumen.inside, lumen.dims, volume.spacingMm(), options.threads);
    if (options.progress && !options.progress(0.5)) {
        return makeError(ErrorCode::Cancelled, "centre line search cancelled");
    }
    LUCENT_ASSIGN_OR_RETURN(const auto chain, cheapestPath(lumen, distance, volume.spacingMm(),
                                                           from, to, options.progress));
    const Affine3 w = volume.worldFromIndex();
    std::vector<Vec3d> points;
    points.reserve(chain.size());
    for (const Vec3i& p : chain) points.push_back(w.apply(toDouble(p)));
    return smoothPath(points, options.spacingMm, options.smoothingMm);
}

}  // namespace lucent::endoscopy
