// Window/level (VOI LUT) mapping of physical values to 8-bit gray, and the named CT presets.
//
// The mapping is DICOM's linear VOI function (PS3.3 C.11.2.1.2.1, "LINEAR") with
// ymin = 0, ymax = 255, width w and centre c:
//   x <= c - 0.5 - (w-1)/2  -> 0
//   x >  c - 0.5 + (w-1)/2  -> 255
//   else y = ((x - (c - 0.5)) / (w-1) + 0.5) * 255, rounded to the nearest integer.
// DICOM requires w >= 1 for LINEAR; for 0 < w < 1 (float data with a small range) the
// "LINEAR_EXACT" function of C.11.2.1.3.2 is used instead: y = ((x - c) / w + 0.5) * 255.
#pragma once

#include <lucent/core/result.h>
#include <lucent/mpr/reslice.h>
#include <lucent/volume/modality_guess.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace lucent::mpr {

struct WindowLevel {
    double window = 1;  // width, in the volume's physical units (HU for CT); > 0
    double level = 0;   // centre
};

struct WindowPreset {
    const char* name;
    WindowLevel windowLevel;
    const char* description;
};

// brain W80 L40, subdural W200 L75, stroke W40 L40, bone W1800 L400, lung W1500 L-600,
// abdomen W400 L50, liver W150 L30, mediastinum W350 L50 (CT, HU).
std::span<const WindowPreset> windowPresets();
std::optional<WindowLevel> windowPreset(std::string_view name);

// Fails with InvalidArgument when the window is not positive or either value is not finite.
Result<void> validate(const WindowLevel& windowLevel);

// The default when none is given: the full data range (W = max - min, L = its middle; W = 1
// for a constant volume).
WindowLevel fullRangeWindow(const ValueRange& range);

// The window a volume opens with: W400 L40 (soft tissue, HU) for CT (tagged or guessed, see
// guessModality), else the full data range.
WindowLevel defaultWindowLevel(const ModalityGuess& modality, const ValueRange& range);

// The 8-bit gray value of one physical value.
std::uint8_t applyWindow(double value, const WindowLevel& windowLevel);

// The image mapped to 8-bit gray, row by row; pixels outside the volume (mask 0) are black.
std::vector<std::uint8_t> windowImage(const SliceImage& image, const WindowLevel& windowLevel);

}  // namespace lucent::mpr
