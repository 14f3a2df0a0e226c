// `lucent render|bench render --segmentation FILE`: the label map drawn in 3D as smooth shaded
// surfaces (render::SegmentLayer) over the anatomy at --anatomy-opacity. The flags are the
// slices' (segmentation_cli.h: same names, same checks), with 3D defaults: opaque surfaces.
#pragma once

#include <lucent/render/scene.h>
#include <lucent/scene/scene_file.h>

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.h"
#include "segmentation_cli.h"

namespace lucent::cli {

struct RenderSegmentsCli {
    SegmentationOptions files;
    double opacity = 1;              // --segment-opacity (surfaces, times each label's own)
    std::vector<std::string> shown;  // --show-segments, the k-th for the k-th layer
    double anatomyOpacity = 0.5;     // --anatomy-opacity
    std::optional<std::vector<std::vector<int>>> shownLabels;  // parsed, one list per layer
};

// Adds --segmentation, --segment-colors, --segment-opacity, --show-segments, --anatomy-opacity.
void addRenderSegmentFlags(CLI::App& cmd, RenderSegmentsCli& s);

// Checks the flags and records them in file.segmentations (over a --scene file's layers;
// flags other than --segmentation need one of the two). --segment-opacity, --anatomy-opacity
// and --show-segments apply to every layer.
Result<void> applyRenderSegmentFlags(const CLI::App* cmd,
                                     RenderSegmentsCli& s,
                                     scene::SceneFile& file);

// Reads file.segmentations' label maps and colours (warnings as for the slices) and sets
// scene.segments; --show-segments becomes the layers' hidden labels. A label map that does not
// overlap the anatomy is left out (warned), so the anatomy renders as without it.
Result<void> addSegmentsToScene(RenderSegmentsCli& s,
                                const InputOptions& input,
                                const Volume& anatomy,
                                scene::SceneFile& file,
                                render::Scene& scene);

}  // namespace lucent::cli
