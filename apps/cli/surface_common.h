// Options and pipeline shared by `lucent surface` and `lucent bench surface`.
#pragma once

#include <lucent/surface/mesh.h>

#include <string>

#include "cli_common.h"

namespace lucent::cli {

struct SurfaceOptions {
    InputOptions input;
    std::string output;
    double iso = 0;
    int smooth = 0;         // Taubin iterations
    double decimate = 1.0;  // fraction of triangles to keep
    bool largest = false;
    bool ras = false;
};

// Adds --iso, --smooth, --decimate, --largest, --ras and the input options.
void addSurfaceOptions(CLI::App& command, SurfaceOptions& options);

// Checks the options that need no input (decimate range, smoothing count, output extension
// when `output` is set).
Result<void> validateSurfaceOptions(const SurfaceOptions& options);

// Extraction plus the requested post-processing; `progress` covers the extraction.
Result<surface::Mesh> buildSurface(const Volume& volume,
                                   const SurfaceOptions& options,
                                   const ProgressFn& progress);

}  // namespace lucent::cli
