// Transforms between named coordinate frames (Image, Probe, Tracker, Reference, ...), as
// PLUS's transform repository keeps them: any transform that a path of stored transforms
// (each used forwards or inverted) joins can be asked for.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/ultrasound/tracked_sequence.h>

#include <string>
#include <vector>

namespace lucent::ultrasound {

class TransformRepository {
public:
    // Stores from->to, replacing an earlier from->to or to->from. InvalidFormat for a
    // singular matrix (it could not be inverted along a path) or a non-finite one.
    Result<void> set(const FrameTransform& transform);
    Result<void> setAll(const std::vector<FrameTransform>& transforms);

    // The matrix mapping `from` coordinates to `to` coordinates along the shortest path of
    // stored transforms. InvalidFormat naming both frames and the frames known when none joins
    // them.
    Result<Affine3> get(const std::string& from, const std::string& to) const;

    std::vector<std::string> frameNames() const;  // sorted

private:
    std::vector<FrameTransform> transforms_;
};

}  // namespace lucent::ultrasound
