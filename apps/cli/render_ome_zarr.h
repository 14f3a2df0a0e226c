// `lucent render` of an OME-Zarr image whose level 0 does not fit --max-memory: the finest
// level that fits (said on stderr), or with --full-resolution level 0 rendered out of core
// (lucent/render/out_of_core.h) within the budget.
#pragma once

#include <lucent/core/result.h>
#include <lucent/scene/scene_file.h>

#include "render_cli.h"

namespace lucent::cli {

// What to render of an OME-Zarr input: out of core (level 0 in slabs), or the level to load.
struct OmeZarrChoice {
    bool outOfCore = false;
    int level = 0;
};

// Level 0 when it fits (in memory, as any input), else --full-resolution's out-of-core render
// or the finest level that fits; refuses (InvalidArgument) when not even the coarsest fits.
Result<OmeZarrChoice> chooseOmeZarrLevel(const RenderCli& c);

// Renders level 0 out of core into -o (with --turntable, its frames into the folder -o, the
// chunks decoded for one frame kept for the next in a cache taking half the budget). Refuses
// what it cannot do in slabs (fly-throughs, segments, overlays, denoising, --save-scene):
// InvalidArgument.
Result<void> renderOmeZarrOutOfCore(const CLI::App* cmd, RenderCli& c, scene::SceneFile& file);

}  // namespace lucent::cli
