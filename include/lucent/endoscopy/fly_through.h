// A fly-through along a lumen path: the eye moves at an even speed (equal arc length between
// frames) along the smoothed path, looking a fixed distance ahead along it, with an up vector
// carried along by parallel transport (the minimal rotation from one view direction to the
// next), so the image never flips or spins about the view as the path turns.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>

#include <optional>
#include <vector>

namespace lucent::endoscopy {

struct FlyOptions {
    int frames = 60;
    double lookAheadMm = 10;  // the point looked at, this far ahead along the path
    double smoothingMm = 4;   // moving average of the path (smoothPath)
    double spacingMm = 0.5;   // resampling of the smoothed path
    // The first frame's up; none: superior (+z), or anterior (-y) when the path starts within
    // 10 degrees of vertical (as render::cameraLookingAt).
    std::optional<Vec3d> up;
};

// One camera placement of a fly-through: unit forward and up, orthogonal.
struct FlyFrame {
    Vec3d eye;
    Vec3d lookAt;  // eye + forward * lookAheadMm
    Vec3d up;
};

// The longest fly-through the library builds (a bound on memory and time, not a taste).
inline constexpr int kMaxFlyFrames = 3600;

// InvalidArgument when the path has fewer than two distinct points, a point is not finite,
// frames is outside 1..kMaxFlyFrames, lookAheadMm or spacingMm is not positive, smoothingMm
// is negative, or `up` is zero or parallel to the path's start.
Result<std::vector<FlyFrame>> flyThrough(const std::vector<Vec3d>& path,
                                         const FlyOptions& options = {});

}  // namespace lucent::endoscopy
