#include <lucent/ultrasound/motorized_sweep.h>

#include <cmath>
#include <numbers>

namespace lucent::ultrasound {

namespace {

// Rotation by deg about the x axis (the transducer's long axis).
Mat3 aboutX(double deg) {
    const double a = deg * std::numbers::pi / 180, c = std::cos(a), s = std::sin(a);
    return Mat3::fromColumns({1, 0, 0}, {0, c, s}, {0, -s, c});
}

}  // namespace

Result<std::vector<PlacedFrame>> placeSweep(std::int64_t frameCount, const Sweep& sweep) {
    const auto bad = [](const char* what) { return makeError(ErrorCode::InvalidArgument, what); };
    if (frameCount < 2)
        return bad("a sweep needs at least 2 frames");
    if (!(sweep.pixelSizeMm >= 1e-4 && sweep.pixelSizeMm <= 100))
        return bad("the pixel size must be 0.0001 to 100 mm");
    if (sweep.kind == SweepKind::Linear &&
        (!(sweep.stepMm >= 1e-3 && sweep.stepMm <= 100) || !(std::abs(sweep.tiltDeg) <= 80)))
        return bad("a linear sweep needs a step of 0.001 to 100 mm and a tilt within +-80 degrees");
    if (sweep.kind == SweepKind::Fan && !(sweep.angleDeg > 0 && sweep.angleDeg <= 180))
        return bad("a fan sweep needs an angle above 0 and at most 180 degrees");
    const Mat3 pixels = Mat3::diagonal({sweep.pixelSizeMm, sweep.pixelSizeMm, sweep.pixelSizeMm});
    std::vector<PlacedFrame> frames;
    for (std::int64_t k = 0; k < frameCount; ++k) {
        Affine3 m;
        if (sweep.kind == SweepKind::Linear) {
            m.linear = aboutX(sweep.tiltDeg) * pixels;
            m.translation = {0, 0, double(k) * sweep.stepMm};
        } else {
            const double t = double(k) / double(frameCount - 1) - 0.5;
            m.linear = aboutX(t * sweep.angleDeg) * pixels;
        }
        frames.push_back({k, m});
    }
    return frames;
}

}  // namespace lucent::ultrasound
