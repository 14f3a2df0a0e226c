// The modality of a volume: its tag when the reader found one, else a guess from the value
// distribution and the format's hints. The one place that decides "is this CT / MR / US" for
// the automatic preset, the default slice window and the 3D planes' window (CLI and viewer).
#pragma once

#include <lucent/volume/volume.h>

#include <string>

namespace lucent {

struct ModalityGuess {
    std::string modality;  // "CT", "MR", "US" or "" (unknown)
    // Why, for people: "DICOM tag", "NIfTI, positive values", "8-bit, 71% zero background,
    // speckle-like histogram", ... ("no modality tag; the values fit no rule" when unknown).
    std::string reason;
    bool guessed = false;  // false: the reader's tag (or nothing known)

    // "MR (guessed: NIfTI, positive values)", "CT", "unknown modality".
    std::string describe() const;
};

// In order: the reader's modality tag (MRI is read as MR); values down to -900 or below (HU
// air) -> CT; NIfTI with non-negative values -> MR; 8-bit with at least 40% zero background,
// the non-zero values peaking in the lowest eighth of the range and a long bright tail (at
// least 15% of them in the upper half: speckle and reflectors) -> US; 8-bit non-negative with
// at least 20% dark background and a tissue peak rising out of a valley -> MR; else unknown.
// The histogram is taken from at most about a million voxels (a regular sample).
ModalityGuess guessModality(const Volume& volume, const ValueRange& range);
ModalityGuess guessModality(const Volume& volume);

}  // namespace lucent
