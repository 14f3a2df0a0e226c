// `--overlay FILE` and its appearance options, shared by the subcommands that fuse a second
// volume over INPUT.
#pragma once

#include <lucent/overlay/colormap.h>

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
};

// Reads the overlay (with INPUT's limits) and resolves its style. Without --overlay-range or
// --overlay-window the range is 25 % to 100 % of the overlay's largest magnitude. Warns when
// it does not overlap `anatomy`.
Result<Overlay> loadOverlay(const OverlayOptions& options,
                            const InputOptions& input,
                            const Volume& anatomy);

}  // namespace lucent::cli
