#include "fly_camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lucent::viewer {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}  // namespace

Result<FlyCamera> FlyCamera::start(const Vec3d& eye, const Vec3d& forward, const Vec3d& up) {
    const Vec3d f = normalize(forward);
    // Gram-Schmidt: the reference up is the given up without its component along forward.
    const Vec3d u = up - f * dot(up, f);
    if (!(length(f) > 0.5) || !(length(u) > 1e-6) || !std::isfinite(length(eye))) {
        return makeError(ErrorCode::InvalidArgument,
                         "fly mode needs a finite eye and a view direction not parallel to up");
    }
    FlyCamera c;
    c.eye_ = eye;
    c.forward0_ = f;
    c.up0_ = normalize(u);
    c.right0_ = cross(c.forward0_, c.up0_);
    return c;
}

Vec3d FlyCamera::forward() const {
    const double yaw = yawDeg_ * kDegToRad, pitch = pitchDeg_ * kDegToRad;
    const Vec3d level = forward0_ * std::cos(yaw) + right0_ * std::sin(yaw);
    return level * std::cos(pitch) + up0_ * std::sin(pitch);
}

Vec3d FlyCamera::up() const {
    // forward() turned a further 90 degrees of pitch: orthogonal to it by construction, and its
    // component along the reference up is cos(pitch) > 0 for |pitch| < 90.
    const double yaw = yawDeg_ * kDegToRad, pitch = pitchDeg_ * kDegToRad;
    const Vec3d level = forward0_ * std::cos(yaw) + right0_ * std::sin(yaw);
    return up0_ * std::cos(pitch) - level * std::sin(pitch);
}

Vec3d FlyCamera::right() const {
    const double yaw = yawDeg_ * kDegToRad;
    return right0_ * std::cos(yaw) - forward0_ * std::sin(yaw);
}

void FlyCamera::move(double forwardMm, double rightMm, double upMm) {
    eye_ = eye_ + forward() * forwardMm + right() * rightMm + up() * upMm;
}

void FlyCamera::turn(double dYawDeg, double dPitchDeg) {
    if (!std::isfinite(dYawDeg) || !std::isfinite(dPitchDeg))
        return;
    yawDeg_ = std::remainder(yawDeg_ + dYawDeg, 360.0);
    pitchDeg_ = std::clamp(pitchDeg_ + dPitchDeg, -kMaxPitchDeg, kMaxPitchDeg);
}

void FlyCamera::setLookAheadMm(double mm) {
    if (mm > 0 && std::isfinite(mm))
        lookAheadMm_ = mm;
}

render::Camera FlyCamera::camera() const {
    // Cannot fail: forward and up are orthonormal and the angle is fixed.
    auto c = render::cameraLookingAt(eye_, eye_ + forward() * lookAheadMm_, up(), kViewAngleDeg);
    return c ? *c : render::Camera{};
}

double flyStepMm(const Volume& volume) {
    const Vec3d& s = volume.spacingMm();
    return 2 * std::min({s.x, s.y, s.z});
}

Vec3d clampToVolume(const Volume& volume, const Vec3d& pointMm) {
    Vec3d p = volume.indexFromWorld().apply(pointMm);
    const auto& d = volume.dims();
    for (int a = 0; a < 3; ++a) p[a] = std::clamp(p[a], 0.0, double(d[a] - 1));
    return volume.worldFromIndex().apply(p);
}

}  // namespace lucent::viewer
