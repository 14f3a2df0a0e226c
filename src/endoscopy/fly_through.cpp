#include <lucent/endoscopy/centerline.h>
#include <lucent/endoscopy/fly_through.h>

#include <algorithm>
#include <cmath>

namespace lucent::endoscopy {

namespace {

constexpr double kPi = 3.14159265358979323846;
// The most points the smoothed path is resampled into: a path kilometres long at 0.5 mm
// would otherwise allocate without bound; past it the spacing grows instead.
constexpr double kMaxPathSamples = 1e6;

Error invalid(const char* message) {
    return makeError(ErrorCode::InvalidArgument, message);
}

// The polyline with its arc lengths, evaluated at any arc length (extrapolated past the end
// along the last segment, so the last frames still look ahead).
class ArcPath {
public:
    explicit ArcPath(std::vector<Vec3d> points) : points_(std::move(points)), arc_(points_.size()) {
        for (std::size_t i = 1; i < points_.size(); ++i)
            arc_[i] = arc_[i - 1] + length(points_[i] - points_[i - 1]);
    }
    double total() const { return arc_.back(); }
    Vec3d at(double s) const {
        if (s >= total()) {
            const Vec3d last = points_.back() - points_[points_.size() - 2];
            const double span = length(last);
            return span > 0 ? points_.back() + last * ((s - total()) / span) : points_.back();
        }
        s = std::max(s, 0.0);
        const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
        const std::size_t i =
            std::clamp<std::size_t>(std::size_t(it - arc_.begin()), 1, points_.size() - 1);
        const double span = arc_[i] - arc_[i - 1];
        const double f = span > 0 ? (s - arc_[i - 1]) / span : 0;
        return points_[i - 1] + (points_[i] - points_[i - 1]) * f;
    }

private:
    std::vector<Vec3d> points_;
    std::vector<double> arc_;
};

// The minimal rotation taking unit a to unit b, applied to u (Rodrigues' formula with the
// unnormalised axis a x b); u is left alone when a and b are (anti)parallel.
Vec3d rotateMinimally(const Vec3d& u, const Vec3d& a, const Vec3d& b) {
    const Vec3d v = cross(a, b);
    const double c = dot(a, b);
    if (!(1 + c > 1e-9))
        return u;
    return u + cross(v, u) + (v * dot(v, u) - u * dot(v, v)) / (1 + c);
}

// u made orthogonal to unit f and of unit length; false when u is (nearly) parallel to f.
bool orthonormalUp(Vec3d& u, const Vec3d& f) {
    u = u - f * dot(u, f);
    const double n = length(u);
    if (!(n > 1e-6))
        return false;
    u = u / n;
    return true;
}

}  // namespace

Result<std::vector<FlyFrame>> flyThrough(const std::vector<Vec3d>& path, const FlyOptions& o) {
    if (o.frames < 1 || o.frames > kMaxFlyFrames)
        return invalid("a fly-through takes 1 to 3600 frames");
    if (!(o.lookAheadMm > 0) || !std::isfinite(o.lookAheadMm) || !(o.spacingMm > 0) ||
        !std::isfinite(o.spacingMm) || !(o.smoothingMm >= 0) || !std::isfinite(o.smoothingMm))
        return invalid("the look-ahead and spacing must be positive, the smoothing not negative");
    for (const Vec3d& p : path) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return invalid("a fly-through path point is not a finite number");
    }
    double rawLength = 0;
    for (std::size_t i = 1; i < path.size(); ++i) rawLength += length(path[i] - path[i - 1]);
    if (!(rawLength > 1e-6) || !std::isfinite(rawLength))
        return invalid("a fly-through path needs at least two distinct points");
    const double spacing = std::max(o.spacingMm, rawLength / kMaxPathSamples);
    const ArcPath smooth(smoothPath(path, spacing, std::min(o.smoothingMm, rawLength)));
    const double total = smooth.total();
    if (!(total > 1e-6))
        return invalid("a fly-through path needs at least two distinct points");

    auto forwardAt = [&](double s) {
        const Vec3d d = smooth.at(s + o.lookAheadMm) - smooth.at(s);
        return d / length(d);
    };
    Vec3d forward = forwardAt(0);
    Vec3d up = o.up.value_or(Vec3d{0, 0, 1});
    if (!o.up && std::abs(forward.z) > std::cos(10 * kPi / 180))
        up = Vec3d{0, -1, 0};
    if (!orthonormalUp(up, forward))
        return invalid("the up direction must not be zero or parallel to the path's start");

    // Frames at even arc length, end points included; between two frames the up vector is
    // transported in steps of at most the path spacing, so a sharp turn between sparse frames
    // still rotates it minimally along the path rather than in one jump.
    std::vector<FlyFrame> frames;
    frames.reserve(std::size_t(o.frames));
    double s = 0;
    for (int f = 0; f < o.frames; ++f) {
        const double target = o.frames == 1 ? 0.0 : total * f / (o.frames - 1);
        const int steps = int(std::ceil((target - s) / spacing));
        for (int k = 1; k <= steps; ++k) {
            const Vec3d next = forwardAt(s + (target - s) * k / steps);
            up = rotateMinimally(up, forward, next);
            orthonormalUp(up, next);  // the rotation keeps up orthogonal: this removes rounding
            forward = next;
        }
        s = target;
        const Vec3d eye = smooth.at(s);
        frames.push_back({eye, eye + forward * o.lookAheadMm, up});
    }
    return frames;
}

}  // namespace lucent::endoscopy
