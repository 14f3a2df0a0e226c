// `lucent info SEQ` for tracked ultrasound sequences: frames, frame size, the transforms
// present and in how many frames their status is OK, timestamps.
#pragma once

#include <lucent/ultrasound/tracked_sequence.h>

#include <nlohmann/json.hpp>

namespace lucent::cli {

void printSequence(const ultrasound::TrackedSequence& sequence);
nlohmann::json sequenceJson(const ultrasound::TrackedSequence& sequence);

}  // namespace lucent::cli
