// Options shared by `lucent slice` and `lucent bench slice`: which plane (or curve), how to
// sample it, and how to map it to gray.
#pragma once

#include <lucent/core/result.h>
#include <lucent/mpr/plane.h>
#include <lucent/mpr/reslice.h>
#include <lucent/mpr/window_level.h>
#include <lucent/volume/volume.h>

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.h"

namespace lucent::cli {

struct SliceCliOptions {
    InputOptions input;
    std::string plane = "axial";
    double index = 0;
    double positionMm = 0;
    double fraction = 0.5;
    std::string normal;
    std::string point;
    double window = 0;
    double level = 0;
    std::string wlPreset;
    double slabMm = 0;
    std::string slabMode = "mip";
    double pixelSpacingMm = 0;
    std::string size;  // "WxH"
    std::string interp = "linear";
    std::string curve;  // JSON path file
    double curveWidthMm = 0;
    bool labels = false;
    // Which of the optional options were given.
    CLI::Option* indexOpt = nullptr;
    CLI::Option* positionOpt = nullptr;
    CLI::Option* fractionOpt = nullptr;
    CLI::Option* windowOpt = nullptr;
    CLI::Option* levelOpt = nullptr;
    CLI::Option* pixelSpacingOpt = nullptr;
    CLI::Option* curveWidthOpt = nullptr;
};

// Adds every slice option (not INPUT or -o) to a command.
void addSliceOptions(CLI::App& command, SliceCliOptions& options);

// What the options resolve to once the volume is known.
struct SliceRequest {
    bool curved = false;
    mpr::Plane plane;
    std::vector<Vec3d> pathMm;
    mpr::ResliceOptions reslice;
    mpr::CurvedOptions curvedOptions;
    std::string description;  // "axial", "oblique", "curved" for messages
};

// Validates the options against the volume (plane inside, index in range, curve file readable)
// without sampling anything. Errors carry the input or curve path.
Result<SliceRequest> resolveSlice(const SliceCliOptions& options,
                                  const Volume& volume,
                                  const ValueRange& range);

// Runs the request.
Result<mpr::SliceImage> runSlice(const SliceRequest& request, const Volume& volume);

// The window the options ask for (preset, explicit, or the full data range).
Result<mpr::WindowLevel> resolveWindow(const SliceCliOptions& options, const ValueRange& range);

}  // namespace lucent::cli
