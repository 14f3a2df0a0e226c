// Placing tracked frames in space: each frame's ImageToReference from its stored transforms
// and the calibration (e.g. ImageToProbe), along a path through the named coordinate frames.
#pragma once

#include <lucent/core/result.h>
#include <lucent/ultrasound/reconstruction.h>
#include <lucent/ultrasound/tracked_sequence.h>

#include <string>
#include <vector>

namespace lucent::ultrasound {

struct Placement {
    std::vector<PlacedFrame> frames;
    std::vector<std::string> notes;  // frames skipped, and why
};

// Every frame whose image status is OK and whose transforms (status OK) and the calibration
// join imageFrame to referenceFrame. InvalidFormat when no frame can be placed (naming the
// frames known), or for a singular calibration matrix.
Result<Placement> placeFrames(const TrackedSequence& sequence,
                              const std::vector<FrameTransform>& calibration,
                              const std::string& imageFrame,
                              const std::string& referenceFrame);

}  // namespace lucent::ultrasound
