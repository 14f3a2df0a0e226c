// `--overlay FILE` and its appearance options, shared by the subcommands that fuse a second
// volume over INPUT.
#pragma once

#include <lucent/overlay/colormap.h>
#include <lucent/scene/scene_file.h>

#include <CLI/CLI.hpp>
#include <string>

#include "cli_common.h"

namespace lucent::cli {

struct OverlayOptions {
    std::string file;
    std::string range;     // "LO,HI"
    std::string window;    // "W,L"
    std::string colormap;  // "" = hot, or two-sided when the overlay holds both signs
    float opacity = 0.5f;
    bool given() const { return !file.empty(); }
};

void addOverlayOptions(CLI::App& command, OverlayOptions& options);

struct Overlay {
    Volume volume;
    overlay::OverlayStyle style;
    bool overlaps = true;  // meets the anatomy in patient space
};

// The flags as a scene's overlay layer: parsed and checked (colour map name, range or window,
// opacity) before anything is loaded.
Result<scene::OverlayLayer> toOverlayLayer(const OverlayOptions& options);

// Reads a layer's overlay (with INPUT's limits) and resolves its style over
// overlay::defaultStyleFor. Warns when it does not overlap `anatomy`.
Result<Overlay> loadOverlayLayer(const scene::OverlayLayer& layer,
                                 const InputOptions& input,
                                 const Volume& anatomy);

// toOverlayLayer, then loadOverlayLayer.
Result<Overlay> loadOverlay(const OverlayOptions& options,
                            const InputOptions& input,
                            const Volume& anatomy);

}  // namespace lucent::cli
