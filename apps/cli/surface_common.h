// Options and pipeline shared by `lucent surface` and `lucent bench surface`.
#pragma once

#include <lucent/surface/mesh.h>

#include <optional>
#include <string>

#include "cli_common.h"
#include "segmentation_cli.h"

namespace lucent::cli {

struct SurfaceOptions {
    InputOptions input;
    std::string output;
    std::optional<double> iso;
    std::optional<int> smooth;  // Taubin iterations; default 0, 10 for --segmentation
    double decimate = 1.0;      // fraction of triangles to keep
    bool largest = false;
    bool ras = false;
    // --segmentation: one mesh per label into the folder `output` instead of an isosurface.
    SegmentationOptions segmentation;
    std::vector<std::string> showSegments;  // "1,4,7" per layer; none = every visible label
    std::string meshFormat = "stl";
};

// Adds --iso, --smooth, --decimate, --largest, --ras and the input options.
void addSurfaceOptions(CLI::App& command, SurfaceOptions& options);

// --smooth, or its default: 0 for an isosurface, 10 for a segmentation's meshes.
inline int smoothIterations(const SurfaceOptions& o) {
    return o.smooth.value_or(o.segmentation.given() ? 10 : 0);
}

// Checks the options that need no input (decimate range, smoothing count, output extension
// when `output` is set).
Result<void> validateSurfaceOptions(const SurfaceOptions& options);

// Extraction plus the requested post-processing; `progress` covers the extraction.
Result<surface::Mesh> buildSurface(const Volume& volume,
                                   const SurfaceOptions& options,
                                   const ProgressFn& progress);

}  // namespace lucent::cli
