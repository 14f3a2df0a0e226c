// The options `lucent reconstruct` and `lucent bench reconstruct` share: the sequence, a PLUS
// config and the flags over it, turned into frames placed in space and reconstruction settings.
#pragma once

#include <lucent/ultrasound/frame_placement.h>
#include <lucent/ultrasound/reconstruction.h>
#include <lucent/ultrasound/tracked_sequence.h>

#include <string>
#include <vector>

#include "cli_common.h"

namespace lucent::cli {

struct ReconstructFlags {
    InputOptions input;
    std::string plusConfig, imageToProbe, imageFrame, referenceFrame;
    std::string spacing, origin, dims, clip, fan, interpolation, compounding, fillHoles;
    int stickLength = 9, sticks = 1, kernelSize = 3;
    double kernelStdev = 1, minKnown = 0;
    // Untracked frames (an image stack or plain volume): a motorised sweep's motion.
    std::string sweep;  // "linear" or "fan"
    double sweepStepMm = 1, sweepTiltDeg = 0, sweepAngleDeg = 60, pixelSizeMm = 0;
};

// INPUT and every option but the output.
void addReconstructFlags(CLI::App& command, ReconstructFlags& flags);

struct ReconstructJob {
    ultrasound::TrackedSequence sequence;  // with --sweep: the frames only, no tracking
    ultrasound::Placement placement;
    ultrasound::ReconstructionSettings settings;
    ultrasound::ReconstructionOptions options;
};

// Checks the outputs against the inputs, reads the config and the sequence, places the frames
// by their tracking or, with --sweep, by the sweep's motion (notes go to stderr).
Result<ReconstructJob> prepareReconstruction(const ReconstructFlags& flags,
                                             const std::vector<io::OutputPath>& outputs);

}  // namespace lucent::cli
