// Untracked 2D frames from a motorised sweep (the probe moved by a motor, not by hand), placed
// from the sweep's known motion. Freehand frames without tracking cannot be placed: their
// poses are unknown, and stacking them as parallel slices is what makes such renders unreadable.
#pragma once

#include <lucent/core/result.h>
#include <lucent/ultrasound/reconstruction.h>

#include <cstdint>
#include <vector>

namespace lucent::ultrasound {

enum class SweepKind {
    Linear,  // frames translated stepMm apart along the elevation axis, each tilted by tiltDeg
    Fan,     // frames rotated about the transducer face (the top row) through angleDeg in all
};

struct Sweep {
    SweepKind kind = SweepKind::Linear;
    double stepMm = 1;
    double tiltDeg = 0;
    double angleDeg = 60;
    double pixelSizeMm = 1;  // in-plane, both axes
};

// ImageToReference of each of frameCount frames: pixel (i, j) lies at (i, j) * pixelSizeMm in the
// frame's plane; the reference z axis is the sweep direction. InvalidArgument for steps, angles
// or pixel sizes out of range.
Result<std::vector<PlacedFrame>> placeSweep(std::int64_t frameCount, const Sweep& sweep);

}  // namespace lucent::ultrasound
